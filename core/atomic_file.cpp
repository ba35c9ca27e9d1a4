#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem {
namespace fs = std::filesystem;

namespace {
fs::path directoryOf(const fs::path& path) {
    fs::path dir = path.parent_path();
    return dir.empty() ? fs::path(".") : dir;
}
}  // namespace

void checkWritableDestination(const fs::path& path, const std::string& flag) {
    const fs::path dir = directoryOf(path);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        throw UsageError(
            fmt::format("{} {}: directory '{}' does not exist", flag, path.string(), dir.string()),
            "create the directory first or choose another output path");
    }
    if (fs::is_directory(path, ec)) {
        throw UsageError(fmt::format("{} {}: is a directory", flag, path.string()),
                         "give a file name, e.g. " + (path / "out.vdb").string());
    }
    if (::access(dir.c_str(), W_OK) != 0) {
        throw UsageError(fmt::format("{} {}: directory '{}' is not writable ({})", flag,
                                     path.string(), dir.string(), std::strerror(errno)),
                         "choose an output path in a directory you can write to");
    }
}

AtomicFile::AtomicFile(fs::path destination) : destination_(std::move(destination)) {
    checkWritableDestination(destination_, "output");
    // mkstemp gives a unique name, so two runs writing the same output never share a temp.
    std::string pattern =
        (directoryOf(destination_) / ("." + destination_.filename().string() + ".tmp-XXXXXX"))
            .string();
    const int fd = ::mkstemp(pattern.data());
    if (fd < 0) {
        throw FileError(fmt::format("cannot create a temporary file next to '{}': {}",
                                    destination_.string(), std::strerror(errno)));
    }
    ::close(fd);
    temp_ = pattern;
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        std::error_code ec;
        fs::remove(temp_, ec);
    }
}

void AtomicFile::commit() {
    // mkstemp creates the file 0600; outputs are ordinary files (0666 less the umask).
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::chmod(temp_.c_str(), 0666 & ~mask);
    std::error_code ec;
    fs::rename(temp_, destination_, ec);
    if (ec) {
        throw FileError(fmt::format("cannot move '{}' to '{}': {}", temp_.string(),
                                    destination_.string(), ec.message()));
    }
    committed_ = true;
}

}  // namespace sdfdem
