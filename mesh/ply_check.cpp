// A PLY file's data against its header (ply_check.h).
#include "mesh/ply_check.h"

#include <fmt/format.h>

#include <cctype>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "mesh/file_extension.h"

namespace sdfdem {

namespace {

struct PlyProperty {
    std::string name;
    bool isList = false;
    int size = 0;                            ///< bytes of a scalar, or of a list's items
    int countSize = 0;                       ///< bytes of a list's count
    bool isSigned = false, isFloat = false;  ///< of the scalar or the list's items
    /// A face's vertex list ("vertex_indices" or "vertex_index" of element "face").
    bool isFaceVertices = false;
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
};

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyHeader {
    PlyFormat format = PlyFormat::Ascii;
    std::vector<PlyElement> elements;
    std::size_t lines = 0;  ///< lines of the header, "ply" to "end_header"
    std::size_t bytes = 0;  ///< bytes of the header, end_header's newline included
};

[[noreturn]] void refuseAt(const std::string& where, const std::string& what) {
    throw InputError(fmt::format("{}: {}", where, what),
                     "the PLY file's header does not describe its data: export it again, or "
                     "correct the counts in its header");
}

// At a line of the header or of an ASCII file's data.
[[noreturn]] void refuse(const std::filesystem::path& path, std::size_t line,
                         const std::string& what) {
    refuseAt(fmt::format("{}:{}", path.string(), line), what);
}

// At a byte of a binary file (counted from the file's start).
std::string atByte(const std::filesystem::path& path, std::uint64_t byte) {
    return fmt::format("{} (byte {})", path.string(), byte);
}

// Bytes of a PLY scalar type (both the 1994 names and the sized ones), 0 if unknown.
int typeSize(const std::string& type) {
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
    if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" ||
        type == "float32")
        return 4;
    if (type == "double" || type == "float64") return 8;
    return 0;
}

// "property TYPE NAME" or "property list COUNTTYPE ITEMTYPE NAME".
PlyProperty readProperty(std::istringstream& words, const std::filesystem::path& path,
                         std::size_t line, const std::string& text) {
    PlyProperty p;
    std::string type;
    words >> type;
    p.isList = type == "list";
    if (p.isList) {
        std::string countType, itemType;
        words >> countType >> itemType;
        p.countSize = typeSize(countType);
        p.size = typeSize(itemType);
        type = itemType;
        if (p.countSize == 0 || p.size == 0)
            refuse(path, line, fmt::format("'{}': unknown type in a list property", text));
    } else {
        p.size = typeSize(type);
        if (p.size == 0) refuse(path, line, fmt::format("'{}': unknown property type", text));
    }
    if (!(words >> p.name)) refuse(path, line, fmt::format("'{}': the property has no name", text));
    p.isFloat = type == "float" || type == "float32" || type == "double" || type == "float64";
    p.isSigned = p.isFloat || type == "char" || type == "short" || type == "int" ||
                 type.rfind("int", 0) == 0;
    return p;
}

PlyFormat readFormat(std::istringstream& words, const std::filesystem::path& path,
                     std::size_t line) {
    std::string format;
    words >> format;
    if (format == "ascii") return PlyFormat::Ascii;
    if (format == "binary_little_endian") return PlyFormat::BinaryLittleEndian;
    if (format == "binary_big_endian") return PlyFormat::BinaryBigEndian;
    refuse(path, line,
           fmt::format("unknown format '{}' (ascii, binary_little_endian or binary_big_endian)",
                       format));
}

// Reads the header, from "ply" to "end_header".
PlyHeader readHeader(std::istream& in, const std::filesystem::path& path) {
    PlyHeader h;
    bool formatSeen = false;
    std::string line;
    while (std::getline(in, line)) {
        ++h.lines;
        h.bytes += line.size() + 1;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (h.lines == 1) {
            if (line != "ply") refuse(path, 1, "a PLY file begins with the line 'ply'");
            continue;
        }
        if (keyword == "format") {
            h.format = readFormat(words, path, h.lines);
            formatSeen = true;
        } else if (keyword == "element") {
            PlyElement e;
            if (!(words >> e.name >> e.count))
                refuse(path, h.lines, fmt::format("'{}' is not 'element NAME COUNT'", line));
            h.elements.push_back(e);
        } else if (keyword == "property") {
            if (h.elements.empty()) refuse(path, h.lines, "a property before any element");
            PlyProperty p = readProperty(words, path, h.lines, line);
            p.isFaceVertices = p.isList && !p.isFloat && h.elements.back().name == "face" &&
                               (p.name == "vertex_indices" || p.name == "vertex_index");
            h.elements.back().properties.push_back(p);
        } else if (keyword == "end_header") {
            if (!formatSeen) refuse(path, h.lines, "the header has no format line");
            return h;
        } else if (keyword != "comment" && keyword != "obj_info" && !keyword.empty()) {
            refuse(path, h.lines, fmt::format("'{}' is not a PLY header line", line));
        }
    }
    refuse(path, h.lines, "the header has no end_header line");
}

// The number of vertices the header declares (element "vertex"), 0 if none.
std::uint64_t vertexCount(const PlyHeader& h) {
    for (const PlyElement& e : h.elements)
        if (e.name == "vertex") return e.count;
    return 0;
}

// A face must name at least one vertex, each of them declared: assimp aborts on an empty face
// and reads past its vertices for an index beyond them. `where`: "FILE:LINE" or atByte().
void checkFace(const std::string& where, std::uint64_t k, std::uint64_t count,
               const std::vector<std::int64_t>& indices, std::uint64_t vertices) {
    if (count == 0) refuseAt(where, fmt::format("face {} has no vertices", k + 1));
    for (std::int64_t i : indices)
        if (i < 0 || static_cast<std::uint64_t>(i) >= vertices)
            refuseAt(where,
                     fmt::format("face {} names vertex {}, but the header declares {} vertices "
                                 "(0 to {})",
                                 k + 1, i, vertices, vertices == 0 ? 0 : vertices - 1));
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

namespace {

// The face lists of one ASCII line whose numbers match the element's properties.
void checkAsciiFace(const std::filesystem::path& path, std::size_t line, const PlyElement& e,
                    std::uint64_t k, const std::vector<std::string>& numbers,
                    std::uint64_t vertices) {
    std::size_t at = 0;
    for (const PlyProperty& p : e.properties) {
        if (!p.isList) {
            ++at;
            continue;
        }
        const std::uint64_t n = std::stoull(numbers[at++]);
        std::vector<std::int64_t> indices;
        for (std::uint64_t i = 0; i < n; ++i, ++at) {
            if (!p.isFaceVertices) continue;
            std::size_t used = 0;
            std::int64_t v = -1;
            try {
                v = std::stoll(numbers[at], &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used != numbers[at].size())
                refuse(path, line,
                       fmt::format("face {}: '{}' is not a vertex index", k + 1, numbers[at]));
            indices.push_back(v);
        }
        if (p.isFaceVertices)
            checkFace(fmt::format("{}:{}", path.string(), line), k, n, indices, vertices);
    }
}

void checkAsciiData(std::istream& in, const PlyHeader& header, const std::filesystem::path& path) {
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
            checkAsciiFace(path, lineNumber, e, k, numbers, vertexCount(header));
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

// An unsigned count of `size` bytes at `p`, in the file's byte order.
std::uint64_t readCount(const unsigned char* p, int size, bool bigEndian) {
    std::uint64_t v = 0;
    for (int i = 0; i < size; ++i) v |= std::uint64_t(p[bigEndian ? size - 1 - i : i]) << (8 * i);
    return v;
}

// An integer list item, sign-extended for the signed types.
std::int64_t readIndex(const unsigned char* p, const PlyProperty& property, bool bigEndian) {
    const std::uint64_t v = readCount(p, property.size, bigEndian);
    const int bits = 8 * property.size;
    if (!property.isSigned || bits == 64 || !(v >> (bits - 1) & 1))
        return static_cast<std::int64_t>(v);
    return static_cast<std::int64_t>(v | (~std::uint64_t(0) << bits));
}

void checkBinaryData(std::istream& in, const PlyHeader& header, const std::filesystem::path& path) {
    const std::vector<char> data{std::istreambuf_iterator<char>(in), {}};
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
    const bool bigEndian = header.format == PlyFormat::BinaryBigEndian;
    const std::uint64_t vertices = vertexCount(header);
    std::uint64_t at = 0;  // offset in the data, after the header
    const auto need = [&](std::uint64_t n, const PlyElement& e, std::uint64_t k) {
        if (n > data.size() - at)
            refuseAt(atByte(path, header.bytes + data.size()),
                     fmt::format("the header declares {} {} elements, but the file ends in "
                                 "number {}",
                                 e.count, e.name, k + 1));
    };
    for (const PlyElement& e : header.elements) {
        for (std::uint64_t k = 0; k < e.count; ++k) {
            for (const PlyProperty& p : e.properties) {
                if (!p.isList) {
                    need(std::uint64_t(p.size), e, k);
                    at += std::uint64_t(p.size);
                    continue;
                }
                need(std::uint64_t(p.countSize), e, k);
                const std::uint64_t n = readCount(bytes + at, p.countSize, bigEndian);
                at += std::uint64_t(p.countSize);
                if (n > (data.size() - at) / std::uint64_t(p.size)) need(data.size() + 1, e, k);
                if (p.isFaceVertices) {
                    std::vector<std::int64_t> indices;
                    for (std::uint64_t i = 0; i < n; ++i)
                        indices.push_back(
                            readIndex(bytes + at + i * std::uint64_t(p.size), p, bigEndian));
                    checkFace(atByte(path, header.bytes + at - std::uint64_t(p.countSize)), k, n,
                              indices, vertices);
                }
                at += n * std::uint64_t(p.size);
            }
        }
    }
    if (at != data.size())
        refuseAt(atByte(path, header.bytes + at),
                 fmt::format("{} bytes after the last element the header declares: a count in "
                             "the header is too small",
                             data.size() - at));
}

bool namedOrBeginsLikePly(const std::filesystem::path& path) {
    const std::string ext = lowerExtension(path);
    if (ext == ".ply") return true;
    std::ifstream in(path, std::ios::binary);
    char magic[4] = {};
    in.read(magic, 4);
    return in.gcount() == 4 && std::string(magic, 3) == "ply" &&
           (magic[3] == '\n' || magic[3] == '\r');
}

}  // namespace

void checkPlyFile(const std::filesystem::path& path) {
    if (!namedOrBeginsLikePly(path)) return;
    std::ifstream in(path, std::ios::binary);
    const PlyHeader header = readHeader(in, path);
    if (header.format == PlyFormat::Ascii) {
        checkAsciiData(in, header, path);
    } else {
        checkBinaryData(in, header, path);
    }
}

}  // namespace sdfdem
