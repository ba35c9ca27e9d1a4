#include "core/output_paths.h"

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem {
namespace fs = std::filesystem;

namespace {

fs::path directoryOf(const fs::path& path) {
    const fs::path dir = path.parent_path();
    return dir.empty() ? fs::path(".") : dir;
}

// What kind of file a path is, for a message.
const char* kindOf(fs::file_type type) {
    switch (type) {
        case fs::file_type::regular:
            return "a file";
        case fs::file_type::directory:
            return "a directory";
        case fs::file_type::character:
            return "a character device";
        case fs::file_type::block:
            return "a block device";
        case fs::file_type::fifo:
            return "a named pipe";
        case fs::file_type::socket:
            return "a socket";
        default:
            return "a special file";
    }
}

// A path made comparable without the file existing: absolute, "." and ".." resolved, and
// symbolic links resolved as far as the path exists.
fs::path comparable(const fs::path& p) {
    std::error_code ec;
    fs::path canonical = fs::weakly_canonical(p, ec);
    if (!ec) return canonical;
    fs::path absolute = fs::absolute(p, ec);
    return (ec ? p : absolute).lexically_normal();
}

// The longest name a file or directory may have on Linux's file systems (NAME_MAX), in bytes.
constexpr std::size_t kNameMax = NAME_MAX;

// The first name in `path` longer than kNameMax, or an empty string.
std::string tooLongName(const fs::path& path) {
    for (const fs::path& part : path) {
        if (part.string().size() > kNameMax) return part.string();
    }
    return {};
}

void refuseLongName(const fs::path& path, const std::string& flag) {
    const std::string name = tooLongName(path);
    if (name.empty()) return;
    throw UsageError(fmt::format("{} {}: the name '{}...' is {} bytes, more than the {} a file "
                                 "name may have",
                                 flag, path.string(), name.substr(0, 32), name.size(), kNameMax),
                     "choose a shorter name");
}

// Creates and removes a file in `dir`: the only sure test (permission bits say nothing of a
// read-only mount, /proc or root).
void tryCreatingFileIn(const fs::path& dir, const fs::path& path, const std::string& flag) {
    std::string probe = (dir / ".sdfdem-probe-XXXXXX").string();
    const int fd = ::mkstemp(probe.data());
    if (fd < 0) {
        throw UsageError(fmt::format("{} {}: cannot create a file in '{}' ({})", flag,
                                     path.string(), dir.string(), std::strerror(errno)),
                         "choose an output path in a directory you can write to");
    }
    ::close(fd);
    ::unlink(probe.c_str());
}

}  // namespace

void OutputPaths::addInput(const fs::path& path, std::string what) {
    if (!path.empty()) inputs_.push_back({path, std::move(what)});
}

void OutputPaths::addOutput(const fs::path& path, std::string flag) {
    if (!path.empty()) outputs_.push_back({path, std::move(flag)});
}

void OutputPaths::check() const {
    checkNoClashes();
    for (const Named& out : outputs_) checkWritableDestination(out.path, out.name);
}

void OutputPaths::checkNoClashes() const {
    for (std::size_t k = 0; k < outputs_.size(); ++k) {
        const Named& out = outputs_[k];
        for (const Named& in : inputs_) {
            if (!sameFile(out.path, in.path)) continue;
            throw UsageError(fmt::format("{} {}: is {} ({}); writing it would destroy that file",
                                         out.name, out.path.string(), in.name, in.path.string()),
                             fmt::format("give {} a file name of its own", out.name));
        }
        for (std::size_t j = 0; j < k; ++j) {
            if (!sameFile(out.path, outputs_[j].path)) continue;
            throw UsageError(fmt::format("{} {}: is the same file as {} ({}); one output would "
                                         "overwrite the other",
                                         out.name, out.path.string(), outputs_[j].name,
                                         outputs_[j].path.string()),
                             "give each output a file name of its own");
        }
    }
}

bool sameFile(const fs::path& a, const fs::path& b) {
    std::error_code ec;
    if (fs::exists(a, ec) && fs::exists(b, ec)) {
        const bool same = fs::equivalent(a, b, ec);
        if (!ec) return same;
    }
    return comparable(a) == comparable(b);
}

void checkDestinationIsFile(const fs::path& path, const std::string& flag) {
    refuseLongName(path, flag);
    const fs::path dir = directoryOf(path);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        throw UsageError(
            fmt::format("{} {}: directory '{}' does not exist", flag, path.string(), dir.string()),
            "create the directory first or choose another output path");
    }
    const fs::file_status status = fs::status(path, ec);
    if (status.type() == fs::file_type::directory) {
        throw UsageError(fmt::format("{} {}: is a directory", flag, path.string()),
                         "give a file name, e.g. " + (path / "out.vdb").string());
    }
    if (fs::exists(status) && status.type() != fs::file_type::regular) {
        throw UsageError(fmt::format("{} {}: exists and is {}, not a file that can be replaced",
                                     flag, path.string(), kindOf(status.type())),
                         "give the name of a regular file: a new one, or one to replace");
    }
}

void checkWritableDestination(const fs::path& path, const std::string& flag) {
    checkDestinationIsFile(path, flag);
    tryCreatingFileIn(directoryOf(path), path, flag);
}

void checkOutputDirectory(const fs::path& dir, const std::string& flag) {
    refuseLongName(dir, flag);
    std::error_code ec;
    const fs::file_status status = fs::status(dir, ec);
    if (fs::exists(status) && status.type() != fs::file_type::directory) {
        throw UsageError(fmt::format("{} {}: exists and is {}, not a directory", flag, dir.string(),
                                     kindOf(status.type())),
                         "give the name of a directory (new or existing) for the outputs");
    }
    // The nearest ancestor that exists must be a directory that takes new entries.
    fs::path existing = fs::absolute(dir, ec).lexically_normal();
    while (!fs::exists(existing, ec) && existing.has_parent_path() &&
           existing.parent_path() != existing)
        existing = existing.parent_path();
    if (!fs::is_directory(existing, ec)) {
        throw UsageError(
            fmt::format("{} {}: '{}' is not a directory", flag, dir.string(), existing.string()),
            "give an output directory whose parents are directories");
    }
    tryCreatingFileIn(existing, dir, flag);
}

void createOutputDirectory(const fs::path& dir, const std::string& flag) {
    checkOutputDirectory(dir, flag);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) {
        throw UsageError(fmt::format("{} {}: cannot create the directory ({})", flag, dir.string(),
                                     ec.message()),
                         "choose an output directory you can write to");
    }
    tryCreatingFileIn(dir, dir, flag);
}

}  // namespace sdfdem
