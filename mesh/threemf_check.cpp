// A 3MF package's entries and root model (threemf_check.h).
#include "mesh/threemf_check.h"

#include <minizip/unzip.h>

#include <fmt/format.h>

#include <cctype>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"

namespace sdfdem {

namespace {

[[noreturn]] void refuse(const std::filesystem::path& path, const std::string& what) {
    throw InputError(fmt::format("{}: {}", path.string(), what),
                     "the 3MF package is damaged or incomplete: export it again");
}

// Every entry's name, each read to its end (its CRC checked); the text of _rels/.rels.
struct PackageContents {
    std::set<std::string> names;
    std::string rootRels;
};

PackageContents readPackage(unzFile zip, const std::filesystem::path& path) {
    PackageContents contents;
    std::vector<char> buffer(1 << 16);
    for (int more = unzGoToFirstFile(zip); more == UNZ_OK; more = unzGoToNextFile(zip)) {
        char name[1024] = {};
        if (unzGetCurrentFileInfo64(zip, nullptr, name, sizeof name - 1, nullptr, 0, nullptr, 0) !=
            UNZ_OK)
            refuse(path, "a zip entry's header cannot be read");
        const std::string entry(name);
        if (unzOpenCurrentFile(zip) != UNZ_OK)
            refuse(path, fmt::format("zip entry '{}' cannot be opened", entry));
        int n = 0;
        while ((n = unzReadCurrentFile(zip, buffer.data(), static_cast<unsigned>(buffer.size()))) >
               0)
            if (entry == "_rels/.rels") contents.rootRels.append(buffer.data(), n);
        const int closed = unzCloseCurrentFile(zip);  // UNZ_CRCERROR for a damaged entry
        if (n < 0 || closed != UNZ_OK)
            refuse(path, fmt::format("zip entry '{}' is damaged (it does not decompress to what "
                                     "its checksum says)",
                                     entry));
        contents.names.insert(entry);
    }
    return contents;
}

// The targets of the relationships in a .rels document whose type names a 3D model.
std::vector<std::string> modelTargets(const std::string& rels) {
    std::vector<std::string> targets;
    for (std::size_t at = rels.find("<Relationship"); at != std::string::npos;
         at = rels.find("<Relationship", at + 1)) {
        const std::size_t end = rels.find('>', at);
        const std::string element = rels.substr(at, end == std::string::npos ? end : end - at);
        if (element.find("3dmodel") == std::string::npos) continue;
        const std::size_t t = element.find("Target=\"");
        if (t == std::string::npos) continue;
        const std::size_t close = element.find('"', t + 8);
        std::string target = element.substr(t + 8, close - (t + 8));
        while (!target.empty() && target.front() == '/') target.erase(0, 1);
        targets.push_back(target);
    }
    return targets;
}

}  // namespace

void checkThreeMfFile(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".3mf") return;
    std::unique_ptr<void, int (*)(unzFile)> zip(unzOpen64(path.c_str()), unzClose);
    if (!zip) refuse(path, "not a zip archive (a 3MF file is a zip package)");
    const PackageContents contents = readPackage(zip.get(), path);
    if (!contents.names.count("_rels/.rels"))
        refuse(path, "the package has no _rels/.rels, which names its 3D model");
    const std::vector<std::string> targets = modelTargets(contents.rootRels);
    if (targets.empty()) refuse(path, "_rels/.rels names no 3D model");
    for (const std::string& t : targets)
        if (!contents.names.count(t))
            refuse(path, fmt::format("the 3D model '{}' that _rels/.rels names is not in the "
                                     "package",
                                     t));
}

}  // namespace sdfdem
