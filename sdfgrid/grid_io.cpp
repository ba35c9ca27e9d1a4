#include "sdfgrid/grid_io.h"

#include <fstream>
#include <mutex>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <string_view>
#include <tuple>

#include <openvdb/io/Archive.h>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/sha256.h"
#include "sdfgrid/foreign_grid_probe.h"

namespace sdfdem {
namespace fs = std::filesystem;

void initializeOpenVdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

namespace {

// io::File::write is Archive::write on an std::ofstream it never checks, so a full disk gives a
// truncated .vdb and no error. This is the same write (the same bytes: a seekable archive with
// Archive's defaults, as io::File has them) on a stream that AtomicFile checks.
class VdbArchiveWriter : public openvdb::io::Archive {
  public:
    void writeTo(std::ostream& os, const openvdb::GridCPtrVec& grids) const {
        Archive::write(os, grids, /*seekable=*/true);
    }
};

// A .vdb that mesh2sdf writes ends with "\nsdfdem-sha256 <64 hex>\n", the SHA-256 of every
// byte before it. OpenVDB's reader ignores bytes after the grids (it reads by the offsets in
// the file's header), and a reader of ours checks the digest before OpenVDB parses the file:
// OpenVDB 10.0 can spend minutes and gigabytes on a damaged metadata length before it fails.
constexpr std::string_view kTrailerTag = "\nsdfdem-sha256 ";
constexpr std::size_t kTrailerSize = kTrailerTag.size() + 64 + 1;

std::string trailerOf(const std::string& bytes) {
    return std::string(kTrailerTag) + sha256Hex(bytes) + "\n";
}

// FileError when the file ends with a trailer whose digest its bytes no longer have. False for
// a file without one (another tool's grid).
bool verifyTrailer(const fs::path& path) {
    std::error_code ec;
    const std::uint64_t size = fs::file_size(path, ec);
    if (ec || size < kTrailerSize) return false;
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(size - kTrailerSize));
    std::string trailer(kTrailerSize, '\0');
    in.read(trailer.data(), static_cast<std::streamsize>(kTrailerSize));
    if (trailer.compare(0, kTrailerTag.size(), kTrailerTag) != 0 || trailer.back() != '\n')
        return false;
    const std::string stored = trailer.substr(kTrailerTag.size(), 64);
    if (sha256OfFile(path, 0, size - kTrailerSize) != stored)
        throw FileError(fmt::format("'{}' is damaged: its bytes no longer match the checksum "
                                    "mesh2sdf wrote at its end",
                                    path.string()),
                        "the file was truncated or changed after it was written; make it "
                        "again with mesh2sdf");
    return true;
}

}  // namespace

void writeGrids(AtomicFile& out, const openvdb::GridCPtrVec& grids) {
    initializeOpenVdb();
    try {
        std::ostringstream archive;
        VdbArchiveWriter().writeTo(archive, grids);
        std::string bytes = archive.str();
        bytes += trailerOf(bytes);
        out.write(bytes);  // one write: AtomicFile::write replaces what the file held
    } catch (const FileError&) {
        throw;
    } catch (const std::exception& e) {
        // OpenVDB may throw once its stream has failed (offsets it cannot tell): the same fault.
        out.fail(e.what());
    }
}

void writeGridFile(const fs::path& path, const openvdb::GridCPtrVec& grids) {
    AtomicFile out(path);
    writeGrids(out, grids);
    out.commit();
}

namespace {

// Opens a .vdb file with a message that says what went wrong in the user's terms. The checksum
// is checked once per read: readGridFile opens the file a second time after listGrids.
enum class Checksum { Verify, AlreadyVerified };

// A foreign grid the child has read, as it was then (its size and modification time): sdfdem
// opens a wall's file to list its grids and again to load one, and one probe is enough while
// the file is unchanged.
struct ProbedFile {
    fs::path path;
    std::uintmax_t size;
    fs::file_time_type modified;
    bool operator<(const ProbedFile& o) const {
        return std::tie(path, size, modified) < std::tie(o.path, o.size, o.modified);
    }
};

std::optional<ProbedFile> probedFileOf(const fs::path& path) {
    std::error_code canonical, size, modified;
    ProbedFile f{fs::weakly_canonical(path, canonical), fs::file_size(path, size),
                 fs::last_write_time(path, modified)};
    if (canonical || size || modified) return std::nullopt;  // then it is probed every time
    return f;
}

// probeForeignGrid, once per unchanged file and process.
void probeForeignGridOnce(const fs::path& path) {
    static std::mutex mutex;
    static std::set<ProbedFile> passed;
    const std::optional<ProbedFile> key = probedFileOf(path);
    {
        const std::lock_guard<std::mutex> lock(mutex);
        if (key && passed.count(*key)) return;
    }
    probeForeignGrid(path, {});
    const std::lock_guard<std::mutex> lock(mutex);
    if (key) passed.insert(*key);
}

void openForReading(openvdb::io::File& file, const fs::path& path,
                    Checksum checksum = Checksum::Verify) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
        throw FileError(fmt::format("'{}': no such file", path.string()),
                        "check the path; grids are made with mesh2sdf IN -o OUT.vdb");
    }
    if (fs::is_directory(path, ec)) {
        throw FileError(fmt::format("'{}' is a directory, not a .vdb file", path.string()));
    }
    // A grid without sdfdem's checksum is tried in a child process first (foreign_grid_probe.h).
    if (checksum == Checksum::Verify && !verifyTrailer(path)) probeForeignGridOnce(path);
    try {
        file.open(/*delayLoad=*/false);
    } catch (const std::exception& e) {
        throw FileError(
            fmt::format("'{}' is not a readable OpenVDB file: {}", path.string(), e.what()),
            "the file may be truncated or of another format; write it again with mesh2sdf");
    }
}

std::string className(openvdb::GridClass c) {
    return openvdb::GridBase::gridClassToString(c);
}

}  // namespace

std::vector<GridListing> listGrids(const fs::path& path) {
    initializeOpenVdb();
    openvdb::io::File file(path.string());
    openForReading(file, path);
    std::vector<GridListing> result;
    try {
        openvdb::GridPtrVecPtr grids = file.readAllGridMetadata();
        for (const auto& g : *grids) {
            GridListing listing{g->getName(), g->valueType(), className(g->getGridClass())};
            if (const auto bytes =
                    g->getMetadata<openvdb::Int64Metadata>(openvdb::GridBase::META_FILE_MEM_BYTES))
                listing.memoryBytes =
                    static_cast<std::uint64_t>(std::max<std::int64_t>(0, bytes->value()));
            result.push_back(listing);
        }
    } catch (const std::exception& e) {
        throw FileError(
            fmt::format("'{}': cannot read grid descriptors: {}", path.string(), e.what()),
            "the file may be truncated; write it again");
    }
    file.close();
    return result;
}

openvdb::GridBase::Ptr readGridFile(const fs::path& path, const std::string& name) {
    const std::vector<GridListing> listing = listGrids(path);
    if (listing.empty()) throw InputError(fmt::format("'{}' holds no grids", path.string()));
    std::string chosen = name;
    if (chosen.empty()) {
        chosen = listing.front().name;
        for (const auto& g : listing) {
            if (g.valueType == "float") {
                chosen = g.name;
                break;
            }
        }
    } else {
        bool found = false;
        std::string names;
        for (const auto& g : listing) {
            found = found || g.name == name;
            names += (names.empty() ? "" : ", ") + ("'" + g.name + "'");
        }
        if (!found) {
            throw InputError(
                fmt::format("'{}' has no grid named '{}'; it holds {}", path.string(), name, names),
                "choose one of those names with --grid");
        }
    }
    openvdb::io::File file(path.string());
    openForReading(file, path, Checksum::AlreadyVerified);  // by listGrids
    try {
        openvdb::GridBase::Ptr grid = file.readGrid(chosen);
        file.close();
        return grid;
    } catch (const std::exception& e) {
        throw FileError(
            fmt::format("'{}': cannot read grid '{}': {}", path.string(), chosen, e.what()),
            "the file may be truncated; write it again");
    }
}

}  // namespace sdfdem
