// An OFF file's data against its header (off_check.h).
#include "mesh/off_check.h"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>

#include "core/error.h"
#include "mesh/file_extension.h"

namespace sdfdem {

namespace {

// The most corners assimp's OFF reader keeps in a face (it drops larger faces silently), and
// the longest line it reads whole.
constexpr std::uint64_t kMaxFaceCorners = 9;
constexpr std::size_t kMaxLineLength = 4095;

[[noreturn]] void refuse(const std::filesystem::path& path, std::size_t line,
                         const std::string& what) {
    throw InputError(fmt::format("{}:{}: {}", path.string(), line, what),
                     "the OFF file's header does not describe its data: export it again, or "
                     "correct the counts in its header (vertices faces edges)");
}

// The text as assimp's OFF reader walks it: tokens across lines, comment lines skipped in the
// header; then one non-blank line per vertex and per face.
class OffText {
  public:
    OffText(const std::filesystem::path& path, std::string text)
        : path_(path), text_(std::move(text)) {}

    // Skips spaces, line ends and, at a token's start, '#' comment lines.
    void nextToken() {
        for (;;) {
            while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_])))
                countLineEnd(text_[at_++]);
            if (at_ >= text_.size() || text_[at_] != '#') return;
            while (at_ < text_.size() && text_[at_] != '\n' && text_[at_] != '\r') ++at_;
        }
    }
    bool startsWith(std::string_view s) const {
        return std::string_view(text_).substr(at_, s.size()) == s;
    }
    void skip(std::size_t n) { at_ += n; }

    // A header count: decimal digits, no sign, within 32 bits (assimp's reader wraps above).
    std::uint64_t count(const char* what, const char* plural) {
        nextToken();
        const std::size_t from = at_;
        std::uint64_t value = 0;  // stops past 32 bits, so it cannot overflow 64
        while (at_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[at_])) &&
               value <= UINT32_MAX)
            value = value * 10 + std::uint64_t(text_[at_++] - '0');
        if (at_ == from)
            refuse(path_, line_, fmt::format("the header has no {} count where one belongs", what));
        if (value > UINT32_MAX)
            refuse(path_, line_,
                   fmt::format("the header declares more {} than a 32-bit count holds ({}...)",
                               plural, text_.substr(from, 24)));
        return value;
    }

    // The next non-blank line, or false at the end.
    bool nextLine(std::string_view& out, std::size_t& lineNumber) {
        while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_])))
            countLineEnd(text_[at_++]);
        if (at_ >= text_.size()) return false;
        const std::size_t from = at_;
        while (at_ < text_.size() && text_[at_] != '\n' && text_[at_] != '\r') {
            if (text_[at_] == '\0')
                refuse(path_, line_, "a NUL byte: the file is binary or damaged, not OFF text");
            ++at_;
        }
        out = std::string_view(text_).substr(from, at_ - from);
        lineNumber = line_;
        if (out.size() > kMaxLineLength)
            refuse(path_, line_,
                   fmt::format("a line of {} characters; the OFF reader takes at "
                               "most {}",
                               out.size(), kMaxLineLength));
        return true;
    }
    std::size_t line() const { return line_; }

  private:
    // "\r\n" counts once; a lone '\r' counts as a line end.
    void countLineEnd(char c) {
        if (c == '\n' || (c == '\r' && (at_ + 1 >= text_.size() || text_[at_ + 1] != '\n')))
            ++line_;
    }

    const std::filesystem::path& path_;
    std::string text_;
    std::size_t at_ = 0;
    std::size_t line_ = 1;
};

struct OffHeader {
    /// Coordinates (+1 homogeneous "4OFF"), normals ("NOFF" +3), texture ("STOFF" +2).
    unsigned numbersPerVertex = 3;
    unsigned colourNumbers = 0;  ///< "COFF": 1 to 4 colour numbers may follow
    std::uint64_t vertices = 0, faces = 0;
    std::size_t countsLine = 1;
};

OffHeader readHeader(OffText& text, const std::filesystem::path& path) {
    OffHeader h;
    text.nextToken();
    // The keyword's prefixes: texture coordinates, colours, normals, homogeneous, dimension.
    bool prefixed = false;
    auto take = [&](std::string_view prefix) {
        if (!text.startsWith(prefix)) return false;
        text.skip(prefix.size());
        prefixed = true;
        return true;
    };
    const bool texture = take("ST");
    const bool colour = take("C");
    const bool normals = take("N");
    const bool homogeneous = take("4");
    const bool dimension = take("n");
    if (text.startsWith("OFF")) {
        text.skip(3);
    } else if (prefixed) {
        // Without the keyword assimp has still taken these characters as its prefixes.
        refuse(path, text.line(), "no OFF keyword: the file should begin with \"OFF\"");
    }
    if (dimension) {
        const std::uint64_t d = text.count("dimension", "dimensions");
        if (d < 1 || d > 3)
            refuse(path, text.line(), fmt::format("a dimension of {}; 1 to 3 are read", d));
        h.numbersPerVertex = unsigned(d);
    }
    h.numbersPerVertex += (homogeneous ? 1 : 0) + (normals ? 3 : 0) + (texture ? 2 : 0);
    h.colourNumbers = colour ? 4 : 0;
    h.vertices = text.count("vertex", "vertices");
    h.countsLine = text.line();
    h.faces = text.count("face", "faces");
    text.count("edge", "edges");
    if (h.vertices == 0 || h.faces == 0)
        refuse(path, h.countsLine,
               fmt::format("the header declares {} vertices and {} faces: a surface needs both",
                           h.vertices, h.faces));
    return h;
}

// Whitespace-separated fields of a line.
bool nextField(std::string_view& line, std::string_view& field) {
    std::size_t i = 0;
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    std::size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    field = line.substr(i, j - i);
    line.remove_prefix(j);
    return !field.empty();
}

template <class T>
bool parseWhole(std::string_view field, T& value) {
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    return ec == std::errc() && end == field.data() + field.size();
}

// Exactly the numbers the header's keyword says (up to 4 more with colours): a face line read
// as a vertex has one too many.
void checkVertexLine(const std::filesystem::path& path, std::size_t line, std::string_view text,
                     std::uint64_t k, const OffHeader& h) {
    std::string_view field;
    unsigned n = 0;
    for (; nextField(text, field) && field[0] != '#'; ++n) {
        if (field.size() > 1 && field[0] == '+') field.remove_prefix(1);
        double x = 0;
        if (!parseWhole(field, x))
            refuse(path, line,
                   fmt::format("vertex {} of {} has '{}' where a number belongs", k + 1, h.vertices,
                               field.substr(0, 40)));
    }
    if (n < h.numbersPerVertex || n > h.numbersPerVertex + h.colourNumbers)
        refuse(path, line,
               fmt::format("vertex {} of {} has {} numbers where {} belong", k + 1, h.vertices, n,
                           h.colourNumbers ? fmt::format("{} to {}", h.numbersPerVertex,
                                                         h.numbersPerVertex + h.colourNumbers)
                                           : std::to_string(h.numbersPerVertex)));
}

void checkFaceLine(const std::filesystem::path& path, std::size_t line, std::string_view text,
                   std::uint64_t k, const OffHeader& h) {
    std::string_view field;
    std::uint64_t corners = 0;
    if (!nextField(text, field) || !parseWhole(field, corners) || corners == 0)
        refuse(
            path, line,
            fmt::format("face {} of {} does not begin with its number of corners", k + 1, h.faces));
    if (corners > kMaxFaceCorners)
        refuse(path, line,
               fmt::format("face {} of {} has {} corners; the OFF reader keeps faces of at most "
                           "{} (split it into triangles)",
                           k + 1, h.faces, corners, kMaxFaceCorners));
    for (std::uint64_t c = 0; c < corners; ++c) {
        std::uint64_t index = 0;
        if (!nextField(text, field) || !parseWhole(field, index))
            refuse(path, line,
                   fmt::format("face {} of {} has {} vertex indices where {} belong", k + 1,
                               h.faces, c, corners));
        if (index >= h.vertices)
            refuse(path, line,
                   fmt::format("face {} of {} refers to vertex {}, but the header declares {} "
                               "vertices (0 to {})",
                               k + 1, h.faces, index, h.vertices, h.vertices - 1));
    }
}

bool namedOrBeginsLikeOff(const std::filesystem::path& path) {
    const std::string ext = lowerExtension(path);
    if (ext == ".off") return true;
    std::ifstream in(path, std::ios::binary);
    char magic[4] = {};
    in.read(magic, 4);
    return in.gcount() == 4 && std::string_view(magic, 3) == "OFF" &&
           std::isspace(static_cast<unsigned char>(magic[3]));
}

}  // namespace

void checkOffFile(const std::filesystem::path& path) {
    if (!namedOrBeginsLikeOff(path)) return;
    std::ifstream in(path, std::ios::binary);
    OffText text(path, std::string(std::istreambuf_iterator<char>(in), {}));
    const OffHeader h = readHeader(text, path);
    const std::uint64_t declared = h.vertices + h.faces;
    std::string_view line;
    std::size_t lineNumber = 0;
    for (std::uint64_t k = 0; k < declared; ++k) {
        if (!text.nextLine(line, lineNumber))
            refuse(path, h.countsLine,
                   fmt::format("the header declares {} vertices and {} faces, {} lines, but {} "
                               "follow it",
                               h.vertices, h.faces, declared, k));
        if (k < h.vertices) {
            checkVertexLine(path, lineNumber, line, k, h);
        } else {
            checkFaceLine(path, lineNumber, line, k - h.vertices, h);
        }
    }
    if (text.nextLine(line, lineNumber))
        refuse(path, lineNumber,
               "data after the last face the header declares: a count in the header is too "
               "small");
}

}  // namespace sdfdem
