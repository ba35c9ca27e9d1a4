#include "mesh/cad_format.h"

#include <algorithm>
#include <cctype>
#include <fstream>

#include "mesh/file_extension.h"

namespace sdfdem {
namespace fs = std::filesystem;

namespace {

std::string upper(std::string s) {
    for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

// The schema name in FILE_SCHEMA(('NAME ...')), upper-cased, or "".
std::string stepSchema(const std::string& head) {
    const std::string h = upper(head);
    const std::size_t at = h.find("FILE_SCHEMA");
    if (at == std::string::npos) return {};
    const std::size_t open = h.find('\'', at);
    if (open == std::string::npos) return {};
    const std::size_t close = h.find('\'', open + 1);
    if (close == std::string::npos) return {};
    std::string name = h.substr(open + 1, close - open - 1);
    // "AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }": the object identifier is noise here.
    if (const std::size_t brace = name.find('{'); brace != std::string::npos) name.resize(brace);
    while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
    return name;
}

// The first two records of a fixed-format IGES file: 80 columns, column 73 the section letter
// ('S' start, or 'G' global when the start section is empty), columns 74–80 a sequence number.
bool looksLikeIges(const std::string& head) {
    std::size_t at = 0;
    for (int record = 0; record < 2; ++record) {
        const std::size_t eol = head.find_first_of("\r\n", at);
        const std::string line =
            head.substr(at, eol == std::string::npos ? std::string::npos : eol - at);
        if (line.size() < 80) return false;
        const char section = line[72];
        if (section != 'S' && section != 'G') return false;
        bool digit = false;
        for (std::size_t i = 73; i < 80; ++i) {
            if (std::isdigit(static_cast<unsigned char>(line[i])))
                digit = true;
            else if (line[i] != ' ')
                return false;
        }
        if (!digit) return false;
        if (eol == std::string::npos) return true;
        at = head.find_first_not_of("\r\n", eol);
        if (at == std::string::npos) return true;
    }
    return true;
}

}  // namespace

CadSniff sniffCadFormat(const fs::path& path) {
    CadSniff s;
    const std::string ext = lowerExtension(path);
    if (ext == ".step" || ext == ".stp") s.extensionClaims = CadFormat::Step;
    if (ext == ".iges" || ext == ".igs") s.extensionClaims = CadFormat::Iges;

    std::ifstream in(path, std::ios::binary);
    if (!in) return s;
    std::string head(64 * 1024, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));

    // STEP: optional byte-order mark and white space, then the exchange structure's keyword.
    std::size_t start = 0;
    if (head.compare(0, 3, "\xEF\xBB\xBF") == 0) start = 3;
    while (start < head.size() && std::isspace(static_cast<unsigned char>(head[start]))) ++start;
    if (upper(head.substr(start, 13)) == "ISO-10303-21;") {
        s.schema = stepSchema(head);
        // IFC shares the syntax; assimp reads it, OpenCASCADE does not.
        if (s.schema.rfind("IFC", 0) == 0) return s;
        s.format = CadFormat::Step;
        return s;
    }
    if (looksLikeIges(head)) s.format = CadFormat::Iges;
    return s;
}

const char* cadFormatName(CadFormat format) {
    switch (format) {
        case CadFormat::Step:
            return "STEP";
        case CadFormat::Iges:
            return "IGES";
        case CadFormat::None:
            break;
    }
    return "";
}

}  // namespace sdfdem
