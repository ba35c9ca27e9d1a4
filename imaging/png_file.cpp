#include "imaging/png_file.h"

#include <string>

#include <fmt/format.h>
#include <stb_image_write.h>

#include "core/error.h"

namespace sdfdem {

std::string encodePng(const Canvas& canvas) {
    // stbi_write_png ignores fwrite's errors (a full disk gives a cut PNG and success), so the
    // picture is encoded in memory and written by AtomicFile, which checks every write.
    std::string bytes;
    const auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                                   static_cast<std::size_t>(size));
    };
    if (!stbi_write_png_to_func(append, &bytes, canvas.width(), canvas.height(), 3,
                                canvas.pixels().data(), canvas.width() * 3))
        throw FileError(
            fmt::format("cannot encode a {} × {} picture as PNG", canvas.width(), canvas.height()));
    return bytes;
}

void writePng(const Canvas& canvas, AtomicFile& out) {
    out.write(encodePng(canvas));
}

void writePng(const Canvas& canvas, const std::filesystem::path& path) {
    AtomicFile out(path);
    writePng(canvas, out);
    out.commit();
}

}  // namespace sdfdem
