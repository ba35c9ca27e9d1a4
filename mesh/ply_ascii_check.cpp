// An ASCII PLY's lines against its header (ply_ascii_check.h).
#include "mesh/ply_ascii_check.h"

#include <fmt/format.h>

#include <cstdint>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"

namespace sdfdem {

namespace {

struct PlyProperty {
    std::string name;
    bool isList = false;
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
};

struct PlyHeader {
    bool ascii = false;
    std::vector<PlyElement> elements;
    std::size_t lines = 0;  ///< lines of the header, "ply" to "end_header"
};

[[noreturn]] void refuse(const std::filesystem::path& path, std::size_t line,
                         const std::string& what) {
    throw InputError(fmt::format("{}:{}: {}", path.string(), line, what),
                     "the PLY file's header does not describe its data: export it again, or "
                     "correct the counts in its header");
}

// Reads the header; `ascii` stays false for a file that is not ASCII PLY.
PlyHeader readHeader(std::istream& in, const std::filesystem::path& path) {
    PlyHeader h;
    std::string line;
    while (std::getline(in, line)) {
        ++h.lines;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (h.lines == 1 && keyword != "ply") return {};
        if (keyword == "format") {
            std::string format;
            words >> format;
            if (format != "ascii") return {};
            h.ascii = true;
        } else if (keyword == "element") {
            PlyElement e;
            if (!(words >> e.name >> e.count))
                refuse(path, h.lines, fmt::format("'{}' is not 'element NAME COUNT'", line));
            h.elements.push_back(e);
        } else if (keyword == "property") {
            if (h.elements.empty()) refuse(path, h.lines, "a property before any element");
            std::string type;
            words >> type;
            PlyProperty p;
            p.isList = type == "list";
            std::string rest;
            while (words >> rest) p.name = rest;  // the last word is the name
            h.elements.back().properties.push_back(p);
        } else if (keyword == "end_header") {
            return h;
        }
    }
    if (h.ascii) refuse(path, h.lines, "the header has no end_header line");
    return {};
}

// How many numbers an element's line must hold; for list properties, from the line itself.
// nullopt when a list's count is not a whole number.
std::optional<std::size_t> expectedNumbers(const PlyElement& e,
                                           const std::vector<std::string>& numbers) {
    std::size_t at = 0;
    for (const PlyProperty& p : e.properties) {
        if (!p.isList) {
            ++at;
            continue;
        }
        if (at >= numbers.size()) return at + 1;
        const std::string& countText = numbers[at];
        if (countText.find_first_not_of("0123456789") != std::string::npos || countText.size() > 9)
            return std::nullopt;
        at += 1 + std::stoul(countText);
    }
    return at;
}

}  // namespace

void checkAsciiPly(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    const PlyHeader header = readHeader(in, path);
    if (!header.ascii) return;
    std::size_t lineNumber = header.lines;
    std::string line;
    for (const PlyElement& e : header.elements) {
        for (std::uint64_t k = 0; k < e.count; ++k) {
            do {
                if (!std::getline(in, line))
                    refuse(path, lineNumber,
                           fmt::format("the header declares {} {} elements, but the file ends "
                                       "after {}",
                                       e.count, e.name, k));
                ++lineNumber;
            } while (line.find_first_not_of(" \t\r") == std::string::npos);
            std::istringstream words(line);
            std::vector<std::string> numbers;
            for (std::string w; words >> w;) numbers.push_back(w);
            const std::optional<std::size_t> expected = expectedNumbers(e, numbers);
            if (expected != numbers.size())
                refuse(path, lineNumber,
                       fmt::format("{} {} of {} has {} numbers where the header's properties "
                                   "call for {}",
                                   e.name, k + 1, e.count, numbers.size(),
                                   expected ? std::to_string(*expected)
                                            : std::string("a whole-number list count")));
        }
    }
    while (std::getline(in, line)) {
        ++lineNumber;
        if (line.find_first_not_of(" \t\r") != std::string::npos)
            refuse(path, lineNumber,
                   "data after the last element the header declares: a count in the header "
                   "is too small");
    }
}

}  // namespace sdfdem
