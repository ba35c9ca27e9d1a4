#include "sdfgrid/grid_io.h"

#include <mutex>
#include <ostream>

#include <openvdb/io/Archive.h>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"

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

}  // namespace

void writeGrids(AtomicFile& out, const openvdb::GridCPtrVec& grids) {
    initializeOpenVdb();
    try {
        out.writeStream([&](std::ostream& os) { VdbArchiveWriter().writeTo(os, grids); });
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

// Opens a .vdb file with a message that says what went wrong in the user's terms.
void openForReading(openvdb::io::File& file, const fs::path& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
        throw FileError(fmt::format("'{}': no such file", path.string()),
                        "check the path; grids are made with mesh2sdf IN -o OUT.vdb");
    }
    if (fs::is_directory(path, ec)) {
        throw FileError(fmt::format("'{}' is a directory, not a .vdb file", path.string()));
    }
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
            result.push_back({g->getName(), g->valueType(), className(g->getGridClass())});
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
    openForReading(file, path);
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
