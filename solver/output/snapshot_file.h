// The snapshot time series of a run: one HDF5 file per snapshot, plus the two index files
// ParaView (snapshots.xdmf) and scripts (snapshots.h5) open. docs/output.md has the layout.
//
//   DIR/walls.h5             wall surfaces in their wall frames, written once
//   DIR/snapshots/NNNNNN.h5  one per snapshot: particles, wall poses, moved wall vertices
//   DIR/snapshots.h5         external links to every snapshot, /time, /step
//   DIR/snapshots.xdmf       a Temporal collection of particles + walls for ParaView
//
// Every file is written to a temporary name and renamed when complete, and the index files
// are rewritten after each snapshot, so a reader (or a crash) never sees a half-written file
// and the index always lists complete snapshots only.
//
// Example:
//   SnapshotWriter out(runDir, {{"die", extractWallSurface(*dieGrid)}}, {"steel"});
//   SnapshotFrame frame;
//   frame.time = t;  frame.step = step;  frame.position = ...;  // 3 per particle, ...
//   frame.walls = {{"die", pose}};
//   out.write(frame);
//   // after a restart from a checkpoint at (t, step):
//   SnapshotWriter again = SnapshotWriter::resume(runDir, t, step, surfaces, materialNames);
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "solver/output/snapshot_contacts.h"
#include "solver/output/wall_surface.h"

namespace sdfdem {

class Hdf5File;

/// Row-major 4×4 identity, the pose of a wall whose frame is the world frame.
constexpr std::array<double, 16> kIdentityPose = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

struct WallFrame {
    std::string name;
    std::array<double, 16> pose = kIdentityPose;  ///< row-major 4×4, x_world = pose · x_wall
};

/// The state of a run at one instant, in SI units, as the snapshot files store it.
struct SnapshotFrame {
    double time = 0;  ///< s
    std::uint64_t step = 0;
    std::vector<double> position, velocity, angularVelocity;  ///< 3 per particle: m, m/s, rad/s
    std::vector<double> radius;                               ///< m
    std::vector<std::uint64_t> id;
    std::vector<std::uint32_t> material;  ///< index into the writer's materialNames
    /// 3 per particle, N: the sum of its contact forces (particles and walls) at the step's
    /// force evaluation; empty: written as zeros.
    std::vector<double> contactForce;
    /// Per particle: its touching contacts, particles and walls; empty: written as zeros.
    std::vector<std::uint32_t> coordination;
    /// The contact dataset ([output] contacts = true); none: the snapshot has no /contacts.
    std::optional<SnapshotContacts> contacts;
    /// Poses of the walls. A wall with a surface that is not listed here is drawn at the
    /// identity pose; a listed wall without a surface only has its pose recorded.
    std::vector<WallFrame> walls;
};

using NamedWallSurfaces = std::vector<std::pair<std::string, WallSurface>>;

/// Whether the writer stores its datasets chunked and compressed (shuffle + deflate; HDF5
/// decompresses on reading, so every reader opens them as before).
enum class SnapshotCompression {
    Auto,  ///< wall surfaces of 1000 vertices or more, and datasets of more than
           ///< kAutoCompressRows rows
    On,    ///< every numeric dataset that is not empty
    Off,   ///< none: contiguous datasets, as small runs have always had
};
/// Above this many rows (particles, contacts) Auto compresses a dataset.
constexpr std::uint64_t kAutoCompressRows = 100000;

class SnapshotWriter {
  public:
    /// Starts a new series: writes DIR/walls.h5 and empty index files, and removes the
    /// snapshots a previous run left in DIR/snapshots (they would not match the new index).
    /// @param dir            the run's output directory; must exist
    /// @param wallSurfaces   name → surface in its wall frame; may be empty. Names are HDF5
    ///                       group names: not empty, no '/', not "." or "..", unique
    /// @param materialNames  names of the material indices, stored with every snapshot
    /// @param materialCoarseGrain  each material's coarse-grain ratio λ, stored with every
    ///                       snapshot (a parcel's powder diameter is its diameter / λ); empty:
    ///                       all 1
    /// @param compression    which datasets are stored compressed
    /// Throws UsageError for a bad wall name, InputError if a file cannot be written.
    SnapshotWriter(std::filesystem::path dir, NamedWallSurfaces wallSurfaces,
                   std::vector<std::string> materialNames,
                   std::vector<double> materialCoarseGrain = {},
                   SnapshotCompression compression = SnapshotCompression::Auto);

    /// Continues a series after a restart from a checkpoint at (time, step): keeps the
    /// snapshots with time <= `time` and step <= `step`, deletes the later ones, rewrites the
    /// index files and continues the numbering. A directory without snapshots starts a new
    /// series. Throws InputError if a snapshot to keep is unreadable, or if a wall surface
    /// no longer matches the vertices the kept snapshots hold.
    /// @param dir, wallSurfaces, materialNames, materialCoarseGrain, compression  as for the
    ///        constructor
    /// @param time  s, the checkpoint's time
    /// @param step  the checkpoint's step
    static SnapshotWriter resume(std::filesystem::path dir, double time, std::uint64_t step,
                                 NamedWallSurfaces wallSurfaces,
                                 std::vector<std::string> materialNames,
                                 std::vector<double> materialCoarseGrain = {},
                                 SnapshotCompression compression = SnapshotCompression::Auto);

    /// Writes DIR/snapshots/NNNNNN.h5, then rewrites both index files. The vectors of `frame`
    /// must agree in length (3 per particle or 1 per particle); that is asserted.
    void write(const SnapshotFrame& frame);

    /// Snapshots in the series, kept ones included.
    std::size_t count() const { return records_.size(); }
    const std::filesystem::path& directory() const { return dir_; }

    /// DIR/snapshots/NNNNNN.h5 for snapshot `number` (six digits, more past 999999).
    static std::filesystem::path snapshotPath(const std::filesystem::path& dir, std::size_t number);

  private:
    struct Resume {
        double time;
        std::uint64_t step;
    };
    // Where a wall's drawn vertices are (relative to DIR, "file.h5:/path") and for which pose.
    struct WallVertices {
        std::array<double, 16> pose = kIdentityPose;
        std::string ref;
    };
    struct Record {
        std::size_t number = 0;
        double time = 0;
        std::uint64_t step = 0;
        std::uint64_t particles = 0;
        bool contacts = false;  ///< the file has /contacts, with these counts
        std::uint64_t pairContacts = 0, wallContacts = 0;
        std::vector<std::string> wallRefs;  ///< per surface, like surfaces_
        std::string xdmf;                   ///< this snapshot's part of snapshots.xdmf
    };

    SnapshotWriter(std::filesystem::path dir, NamedWallSurfaces wallSurfaces,
                   std::vector<std::string> materialNames, std::vector<double> materialCoarseGrain,
                   SnapshotCompression compression, std::optional<Resume> resume);
    Hdf5File createFile(const std::filesystem::path& path) const;
    void compressWallVertices(Hdf5File& f) const;
    void keepSnapshots(const Resume& resume);
    Record readKeptSnapshot(const Hdf5File& f, std::size_t number, double time, std::uint64_t step);
    std::string xdmfGrid(const Record& record) const;
    void writeWalls() const;
    void writeIndex() const;

    std::filesystem::path dir_;
    NamedWallSurfaces surfaces_;
    std::vector<std::string> materialNames_;
    std::vector<double> materialCoarseGrain_;  ///< one per name
    SnapshotCompression compression_ = SnapshotCompression::Auto;
    std::vector<WallVertices> wallState_;  ///< per surface: the last snapshot's vertices
    std::vector<Record> records_;
};

}  // namespace sdfdem
