#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "core/error.h"
#include "core/output_paths.h"

namespace sdfdem {
namespace fs = std::filesystem;

namespace {

fs::path directoryOf(const fs::path& path) {
    fs::path dir = path.parent_path();
    return dir.empty() ? fs::path(".") : dir;
}

// The temporary's name beside the destination. Long names are cut so that the temporary's
// name stays within the 255 bytes a name may have whenever the destination's does.
fs::path temporaryPattern(const fs::path& destination) {
    const std::string name = destination.filename().string().substr(0, 200);
    return directoryOf(destination) / ("." + name + ".tmp-XXXXXX");
}

const char* kNoSpaceHint = "free space on the disk, or choose an output on another disk";

// Writes all of `bytes` to `fd`, through short writes and interrupted calls; false and errno
// set when a write fails.
bool writeAll(int fd, std::string_view bytes) {
    while (!bytes.empty()) {
        const ssize_t n = ::write(fd, bytes.data(), bytes.size());
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            if (n == 0) errno = EIO;
            return false;
        }
        bytes.remove_prefix(static_cast<std::size_t>(n));
    }
    return true;
}

}  // namespace

AtomicFile::AtomicFile(fs::path destination) : destination_(std::move(destination)) {
    checkDestinationIsFile(destination_, "output");
    // mkstemp gives a unique name, so two runs writing the same output never share a temp.
    std::string pattern = temporaryPattern(destination_).string();
    const int fd = ::mkstemp(pattern.data());
    if (fd < 0) {
        throw FileError(fmt::format("cannot create a temporary file next to '{}': {}",
                                    destination_.string(), std::strerror(errno)),
                        "choose an output path in a directory you can write to");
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

void AtomicFile::write(std::string_view bytes) {
    const int fd = ::open(temp_.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd < 0) fail(std::strerror(errno));
    const bool written = writeAll(fd, bytes);
    const int writeErrno = errno;
    // close() can report what the file system deferred (NFS, quotas).
    const bool closed = ::close(fd) == 0;
    if (!written) fail(std::strerror(writeErrno));
    if (!closed) fail(std::strerror(errno));
}

void AtomicFile::writeStream(const std::function<void(std::ostream&)>& writer) {
    errno = 0;
    std::ofstream os(temp_, std::ios::binary | std::ios::trunc);
    if (!os) fail(errno != 0 ? std::strerror(errno) : "cannot open the temporary file");
    writer(os);
    os.close();  // flushes; a failure there or in any write before leaves the stream failed
    // errno normally still holds the failed write's reason: a stream writes nothing after one.
    if (!os) fail(errno != 0 ? std::strerror(errno) : "a write failed");
}

void AtomicFile::fail(const std::string& reason) {
    failed_ = true;
    throw FileError(fmt::format("cannot write '{}': {} (the file is left as it was)",
                                destination_.string(), reason),
                    kNoSpaceHint);
}

void AtomicFile::sync() {
    if (failed_) {
        throw FileError(fmt::format("'{}' was not written completely (the file is left as it was)",
                                    destination_.string()),
                        kNoSpaceHint);
    }
    if (synced_) return;
    // A full disk can show only now (delayed allocation), and a rename of a file whose data
    // never reached the disk would put an empty file under the destination's name after a
    // crash.
    const int fd = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(std::strerror(errno));
    // EINVAL: a file that cannot be synchronised (not one mkstemp makes); nothing to flush.
    const bool synced = ::fsync(fd) == 0 || errno == EINVAL;
    const int syncErrno = errno;
    ::close(fd);
    if (!synced) fail(std::strerror(syncErrno));
    synced_ = true;
}

void AtomicFile::rename() {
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

void AtomicFile::commit() {
    sync();
    rename();
}

void AtomicFile::commitAll(const std::vector<AtomicFile*>& files) {
    for (AtomicFile* f : files) f->sync();
    for (AtomicFile* f : files) f->rename();
}

}  // namespace sdfdem
