// A 3MF package's entries and root model (threemf_check.h).
#include "mesh/threemf_check.h"

#include <minizip/unzip.h>
#include <pugixml.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "mesh/file_extension.h"

namespace sdfdem {

namespace {

[[noreturn]] void refuse(const std::filesystem::path& path, const std::string& what) {
    throw InputError(fmt::format("{}: {}", path.string(), what),
                     "the 3MF package is damaged or incomplete: export it again");
}

// Every entry's name and size, each read to its end (its CRC checked); the text of _rels/.rels.
struct PackageContents {
    std::map<std::string, std::uint64_t> sizes;
    std::string rootRels;
};

// assimp looks an entry up by a rewritten name ('\\' to '/', leading "./" and "/" dropped,
// "a/../" folded), keeps only names of at most 256 bytes, and keeps a name's bytes past a NUL.
// A part name of the Open Packaging Conventions (ECMA-376 Part 2, 9.1.1) has none of those
// forms. Only such plain names are looked up here, so that a name found here is the name
// assimp finds.
bool isPlainPartName(const std::string& name) {
    return !name.empty() && name.size() <= 255 &&
           name.find_first_of(std::string("\\\0", 2)) == std::string::npos && name.front() != '.' &&
           name.front() != '/' && name.find("/./") == std::string::npos &&
           name.find("/../") == std::string::npos;
}

// Reads the current entry to its end. minizip checks the CRC only when the entry gave all the
// bytes its header declares; a deflate stream that ends early is caught by counting them.
// `rels` (when not null) receives the text of _rels/.rels.
void readEntry(unzFile zip, const std::string& entry, std::uint64_t declared,
               std::vector<char>& buffer, std::string* rels, const std::filesystem::path& path) {
    if (unzOpenCurrentFile(zip) != UNZ_OK)
        refuse(path, fmt::format("zip entry '{}' cannot be opened", entry));
    std::uint64_t got = 0;
    int n = 0;
    while ((n = unzReadCurrentFile(zip, buffer.data(), static_cast<unsigned>(buffer.size()))) > 0) {
        got += static_cast<std::uint64_t>(n);
        if (rels && entry == "_rels/.rels") rels->append(buffer.data(), n);
    }
    const int closed = unzCloseCurrentFile(zip);  // UNZ_CRCERROR for a damaged entry
    if (n < 0 || closed != UNZ_OK)
        refuse(path, fmt::format("zip entry '{}' is damaged (it does not decompress to what "
                                 "its checksum says)",
                                 entry));
    if (got != declared)
        refuse(path, fmt::format("zip entry '{}' is damaged: it decompresses to {} bytes, its "
                                 "header says {}",
                                 entry, got, declared));
}

PackageContents readPackage(unzFile zip, const std::filesystem::path& path) {
    PackageContents contents;
    std::vector<char> buffer(1 << 16);
    for (int more = unzGoToFirstFile(zip); more == UNZ_OK; more = unzGoToNextFile(zip)) {
        char name[1024] = {};
        unz_file_info64 info{};
        if (unzGetCurrentFileInfo64(zip, &info, name, sizeof name - 1, nullptr, 0, nullptr, 0) !=
            UNZ_OK)
            refuse(path, "a zip entry's header cannot be read");
        const std::string entry(name, std::min<std::size_t>(info.size_filename, sizeof name - 1));
        const bool first =
            isPlainPartName(entry) && contents.sizes.emplace(entry, info.uncompressed_size).second;
        readEntry(zip, entry, info.uncompressed_size, buffer, first ? &contents.rootRels : nullptr,
                  path);
    }
    return contents;
}

// The root model's name, as assimp 5.2 finds it: _rels/.rels parsed with pugixml (the parser
// assimp uses, so the two agree on what parses), the first <Relationship> under the top-level
// <Relationships> with an Id, a Target and the 3D-model start-part Type; one or two leading '/'
// taken off the target.
std::string rootModelName(const std::string& rels, const std::filesystem::path& path) {
    pugi::xml_document document;
    const pugi::xml_parse_result parsed = document.load_buffer(rels.data(), rels.size());
    if (!parsed)
        refuse(path, fmt::format("_rels/.rels is not well-formed XML ({} at byte {})",
                                 parsed.description(), parsed.offset));
    static const std::string modelType =
        "http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel";
    for (const pugi::xml_node list : document.children("Relationships"))
        for (const pugi::xml_node r : list.children("Relationship")) {
            const std::string id = r.attribute("Id").as_string();
            const std::string type = r.attribute("Type").as_string();
            std::string target = r.attribute("Target").as_string();
            if (id.empty() || target.empty() || type != modelType) continue;
            for (int i = 0; i < 2 && !target.empty() && target.front() == '/'; ++i)
                target.erase(0, 1);
            if (!isPlainPartName(target))
                refuse(path,
                       fmt::format("_rels/.rels names the 3D model '{}', which is not a valid "
                                   "part name (at most 255 bytes, '/' between segments, no "
                                   "'.' or '..' segments)",
                                   target));
            return target;
        }
    refuse(path, "_rels/.rels names no 3D model (no Relationship of type " + modelType + ")");
}

}  // namespace

void checkThreeMfFile(const std::filesystem::path& path) {
    const std::string ext = lowerExtension(path);
    if (ext != ".3mf") return;
    std::unique_ptr<void, int (*)(unzFile)> zip(unzOpen64(path.c_str()), unzClose);
    if (!zip) refuse(path, "not a zip archive (a 3MF file is a zip package)");
    const PackageContents contents = readPackage(zip.get(), path);
    if (!contents.sizes.count("_rels/.rels"))
        refuse(path, "the package has no _rels/.rels, which names its 3D model");
    const std::string model = rootModelName(contents.rootRels, path);
    const auto entry = contents.sizes.find(model);
    if (entry == contents.sizes.end())
        refuse(path, fmt::format("the 3D model '{}' that _rels/.rels names is not in the package",
                                 model));
    if (entry->second == 0) refuse(path, fmt::format("the 3D model '{}' is empty", model));
}

}  // namespace sdfdem
