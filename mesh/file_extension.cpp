// A file's extension in lower case (file_extension.h).
#include "mesh/file_extension.h"

#include <cctype>

namespace sdfdem {

std::string lowerExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

}  // namespace sdfdem
