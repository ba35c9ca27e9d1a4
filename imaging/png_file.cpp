#include "imaging/png_file.h"

#include <fmt/format.h>
#include <stb_image_write.h>

#include "core/atomic_file.h"
#include "core/error.h"

namespace sdfdem {

void writePng(const Canvas& canvas, const std::filesystem::path& path) {
    AtomicFile out(path);
    if (!stbi_write_png(out.tempPath().c_str(), canvas.width(), canvas.height(), 3,
                        canvas.pixels().data(), canvas.width() * 3))
        throw FileError(fmt::format("cannot write the picture '{}'", path.string()));
    out.commit();
}

}  // namespace sdfdem
