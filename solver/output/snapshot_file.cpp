#include "solver/output/snapshot_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "solver/output/build_attributes.h"
#include "solver/output/hdf5_file.h"

namespace sdfdem {
namespace fs = std::filesystem;

namespace {

constexpr const char* kWallsFile = "walls.h5";
constexpr const char* kIndexFile = "snapshots.h5";
constexpr const char* kXdmfFile = "snapshots.xdmf";
constexpr const char* kSnapshotDir = "snapshots";

std::string snapshotFileName(std::size_t number) {
    return fmt::format("{:06d}.h5", number);
}

// Relative to DIR, as the XDMF file and the external links refer to it.
std::string snapshotRelative(std::size_t number) {
    return std::string(kSnapshotDir) + "/" + snapshotFileName(number);
}

std::string wallsVerticesRef(const std::string& wall) {
    return fmt::format("{}:/{}/vertices", kWallsFile, wall);
}

// "000123.h5" → 123; anything else (including AtomicFile's temporaries) → nullopt.
std::optional<std::size_t> snapshotNumber(const std::string& fileName) {
    const std::size_t digits = fileName.size() > 3 ? fileName.size() - 3 : 0;
    if (digits == 0 || fileName.compare(digits, 3, ".h5") != 0) return std::nullopt;
    if (!std::all_of(fileName.begin(), fileName.begin() + static_cast<std::ptrdiff_t>(digits),
                     [](unsigned char c) { return std::isdigit(c) != 0; })) {
        return std::nullopt;
    }
    return static_cast<std::size_t>(std::stoull(fileName.substr(0, digits)));
}

// The snapshot files in DIR/snapshots, by number.
std::vector<std::pair<std::size_t, fs::path>> listSnapshots(const fs::path& dir) {
    std::vector<std::pair<std::size_t, fs::path>> files;
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(dir / kSnapshotDir, ec)) {
        if (auto n = snapshotNumber(e.path().filename().string())) files.emplace_back(*n, e.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

// Temporaries AtomicFile leaves only when the process is killed (".NAME.tmp-XXXXXX"). Only
// those of our own file names are removed: the directory also holds other writers' files.
void removeStaleTemporaries(const fs::path& dir) {
    auto ours = [](const std::string& name, bool inSnapshots) {
        const std::size_t tmp = name.rfind(".tmp-");
        if (name.empty() || name[0] != '.' || tmp == std::string::npos) return false;
        const std::string base = name.substr(1, tmp - 1);
        if (inSnapshots) return snapshotNumber(base).has_value();
        return base == kWallsFile || base == kIndexFile || base == kXdmfFile;
    };
    for (const bool inSnapshots : {false, true}) {
        std::error_code ec;
        const fs::path d = inSnapshots ? dir / kSnapshotDir : dir;
        std::vector<fs::path> stale;
        for (const fs::directory_entry& e : fs::directory_iterator(d, ec)) {
            if (ours(e.path().filename().string(), inSnapshots)) stale.push_back(e.path());
        }
        for (const fs::path& p : stale) fs::remove(p, ec);
    }
}

void removeFile(const fs::path& p) {
    std::error_code ec;
    if (!fs::remove(p, ec) && ec) {
        throw FileError(fmt::format("cannot remove '{}': {}", p.string(), ec.message()));
    }
}

std::string xmlEscape(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    for (char c : s) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&apos;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

// x_world = pose · x_wall, computed in double and stored as float like the wall-frame ones.
std::vector<float> transformVertices(const std::vector<float>& v,
                                     const std::array<double, 16>& pose) {
    std::vector<float> out(v.size());
    for (std::size_t i = 0; i + 2 < v.size(); i += 3) {
        const double x = v[i], y = v[i + 1], z = v[i + 2];
        for (int r = 0; r < 3; ++r) {
            out[i + r] = static_cast<float>(pose[4 * r] * x + pose[4 * r + 1] * y +
                                            pose[4 * r + 2] * z + pose[4 * r + 3]);
        }
    }
    return out;
}

void checkWallNames(const NamedWallSurfaces& surfaces) {
    for (std::size_t i = 0; i < surfaces.size(); ++i) {
        const std::string& name = surfaces[i].first;
        // The name becomes an HDF5 group (/walls/NAME) and part of XDMF data paths.
        if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos) {
            throw UsageError(
                fmt::format("wall name '{}' cannot name the wall in output files", name),
                "give the wall a name without '/', other than '.' and '..'");
        }
        for (std::size_t j = 0; j < i; ++j) {
            if (surfaces[j].first == name) {
                throw UsageError(fmt::format("two walls are named '{}'", name),
                                 "give every wall its own name");
            }
        }
    }
}

}  // namespace

fs::path SnapshotWriter::snapshotPath(const fs::path& dir, std::size_t number) {
    return dir / kSnapshotDir / snapshotFileName(number);
}

SnapshotWriter::SnapshotWriter(fs::path dir, NamedWallSurfaces wallSurfaces,
                               std::vector<std::string> materialNames,
                               std::vector<double> materialCoarseGrain,
                               SnapshotCompression compression)
    : SnapshotWriter(std::move(dir), std::move(wallSurfaces), std::move(materialNames),
                     std::move(materialCoarseGrain), compression, std::nullopt) {}

SnapshotWriter SnapshotWriter::resume(fs::path dir, double time, std::uint64_t step,
                                      NamedWallSurfaces wallSurfaces,
                                      std::vector<std::string> materialNames,
                                      std::vector<double> materialCoarseGrain,
                                      SnapshotCompression compression) {
    return SnapshotWriter(std::move(dir), std::move(wallSurfaces), std::move(materialNames),
                          std::move(materialCoarseGrain), compression, Resume{time, step});
}

SnapshotWriter::SnapshotWriter(fs::path dir, NamedWallSurfaces wallSurfaces,
                               std::vector<std::string> materialNames,
                               std::vector<double> materialCoarseGrain,
                               SnapshotCompression compression, std::optional<Resume> resume)
    : dir_(std::move(dir)),
      surfaces_(std::move(wallSurfaces)),
      materialNames_(std::move(materialNames)),
      materialCoarseGrain_(std::move(materialCoarseGrain)),
      compression_(compression) {
    if (materialCoarseGrain_.empty()) materialCoarseGrain_.assign(materialNames_.size(), 1.0);
    SDFDEM_ASSERT(materialCoarseGrain_.size() == materialNames_.size(),
                  "snapshot: one coarse-grain ratio per material name");
    checkWallNames(surfaces_);
    std::error_code ec;
    if (!fs::is_directory(dir_, ec)) {
        throw UsageError(fmt::format("output directory '{}' does not exist", dir_.string()));
    }
    fs::create_directories(dir_ / kSnapshotDir, ec);
    if (ec) {
        throw UsageError(
            fmt::format("cannot create '{}': {}", (dir_ / kSnapshotDir).string(), ec.message()));
    }
    removeStaleTemporaries(dir_);
    for (const auto& [name, surface] : surfaces_) {
        SDFDEM_ASSERT(surface.vertices.size() % 3 == 0 && surface.triangles.size() % 3 == 0,
                      "wall surface: 3 coordinates per vertex, 3 indices per triangle");
        wallState_.push_back({kIdentityPose, wallsVerticesRef(name)});
    }
    writeWalls();
    if (resume) {
        keepSnapshots(*resume);
    } else {
        for (const auto& file : listSnapshots(dir_)) removeFile(file.second);
    }
    writeIndex();
}

// zlib level 1. Measured on a gear die-fill snapshot (10,661 particles and the moving shoe's
// 1.1 M vertices): with the shuffle filter, level 9 makes the particle arrays 1 % smaller than
// level 1 for 5 times the write time, level 6 the whole file 13 % smaller for 1.7 times.
constexpr int kDeflateLevel = 1;

Hdf5File SnapshotWriter::createFile(const fs::path& path) const {
    Hdf5File f = Hdf5File::create(path);
    if (compression_ == SnapshotCompression::On) f.setCompression(kDeflateLevel, 1);
    if (compression_ == SnapshotCompression::Auto) {
        f.setCompression(kDeflateLevel, kAutoCompressRows + 1);
    }
    return f;
}

// Under Auto, wall vertices are compressed from a thousand on: moved by a rigid pose they
// deflate to a tenth (the gear fill's shoe: 0.55 MB to 0.05 MB a snapshot), and a moving wall
// writes a copy into every snapshot. Below that (a plane's square, the poses) a chunk index
// costs more than it saves.
constexpr std::uint64_t kAutoCompressWallRows = 1000;

void SnapshotWriter::compressWallVertices(Hdf5File& f) const {
    if (compression_ == SnapshotCompression::Auto) {
        f.setCompression(kDeflateLevel, kAutoCompressWallRows);
    }
}

void SnapshotWriter::writeWalls() const {
    AtomicFile out(dir_ / kWallsFile);
    Hdf5File f = createFile(out.tempPath());
    compressWallVertices(f);
    for (const auto& [name, s] : surfaces_) {
        f.writeFloats("/" + name + "/vertices", s.vertices.data(), {s.vertexCount(), 3});
        f.writeUInt32s("/" + name + "/triangles", s.triangles.data(), {s.triangleCount(), 3});
    }
    f.close();
    out.commit();
}

void SnapshotWriter::keepSnapshots(const Resume& resume) {
    bool keeping = true;
    for (const auto& [number, path] : listSnapshots(dir_)) {
        if (keeping) {
            try {
                const Hdf5File f = Hdf5File::openReadOnly(path);
                const double time = f.readAttributeDouble("/", "time");
                const auto step = static_cast<std::uint64_t>(f.readAttributeInt("/", "step"));
                if (time <= resume.time && step <= resume.step) {
                    records_.push_back(readKeptSnapshot(f, number, time, step));
                    continue;
                }
            } catch (const InputError& e) {
                throw InputError(fmt::format("cannot continue the snapshot series: {}", e.what()),
                                 e.hint().empty() ? "remove the unreadable snapshot and the "
                                                    "ones after it, or use a new output "
                                                    "directory"
                                                  : e.hint());
            }
            keeping = false;  // the first later snapshot: it and all after it go
        }
        removeFile(path);
    }
}

SnapshotWriter::Record SnapshotWriter::readKeptSnapshot(const Hdf5File& f, std::size_t number,
                                                        double time, std::uint64_t step) {
    Record rec;
    rec.number = number;
    rec.time = time;
    rec.step = step;
    const Hdf5Shape shape = f.datasetShape("/radius");
    rec.particles = shape.empty() ? 1 : shape[0];
    if (f.exists("/contacts/pairs/overlap") && f.exists("/contacts/walls/overlap")) {
        rec.contacts = true;
        rec.pairContacts = f.datasetShape("/contacts/pairs/overlap").at(0);
        rec.wallContacts = f.datasetShape("/contacts/walls/overlap").at(0);
    }
    for (std::size_t i = 0; i < surfaces_.size(); ++i) {
        // Not a structured binding: C++17 lambdas cannot capture one (clang refuses).
        const std::string& name = surfaces_[i].first;
        const WallSurface& surface = surfaces_[i].second;
        const std::string group = "/walls/" + name;
        WallVertices& state = wallState_[i];
        if (!f.hasAttribute(group, "vertices")) {  // a wall added since: at the identity
            state = {kIdentityPose, wallsVerticesRef(name)};
            rec.wallRefs.push_back(state.ref);
            continue;
        }
        state.ref = f.readAttributeString(group, "vertices");
        const std::vector<double> pose = f.readDoubles(group + "/pose");
        if (pose.size() != 16) {
            throw InputError(fmt::format("'{}': {}/pose is not 4 × 4", f.path().string(), group));
        }
        std::copy(pose.begin(), pose.end(), state.pose.begin());
        // Vertices this snapshot holds must still fit the triangles in walls.h5.
        const std::string own = snapshotRelative(number) + ":";
        if (state.ref.compare(0, own.size(), own) == 0) {
            const Hdf5Shape have = f.datasetShape(state.ref.substr(own.size()));
            const Hdf5Shape want = {surface.vertexCount(), 3};
            if (have != want) {
                throw InputError(
                    fmt::format("'{}': wall '{}' has {} vertices, its surface now {}",
                                f.path().string(), name, have.empty() ? 0 : have[0], want[0]),
                    "the wall grid changed since the run started; continue the run in a new "
                    "output directory");
            }
        }
        rec.wallRefs.push_back(state.ref);
    }
    rec.xdmf = xdmfGrid(rec);
    return rec;
}

void SnapshotWriter::write(const SnapshotFrame& frame) {
    const std::size_t n = frame.radius.size();
    SDFDEM_ASSERT(frame.position.size() == 3 * n && frame.velocity.size() == 3 * n &&
                      frame.angularVelocity.size() == 3 * n,
                  "snapshot: position, velocity and angularVelocity need 3 values per radius");
    SDFDEM_ASSERT(frame.id.size() == n && frame.material.size() == n,
                  "snapshot: id and material need one value per radius");
    SDFDEM_ASSERT((frame.contactForce.empty() || frame.contactForce.size() == 3 * n) &&
                      (frame.coordination.empty() || frame.coordination.size() == n),
                  "snapshot: contactForce and coordination need 3 and 1 values per radius");

    Record rec;
    rec.number = records_.empty() ? 0 : records_.back().number + 1;
    rec.time = frame.time;
    rec.step = frame.step;
    rec.particles = n;
    std::vector<WallVertices> state = wallState_;  // adopted only once the file is in place

    AtomicFile out(snapshotPath(dir_, rec.number));
    Hdf5File f = createFile(out.tempPath());
    writeBuildAttributes(f);
    f.writeAttribute("/", "time", frame.time);
    f.writeAttribute("/", "step", frame.step);
    f.writeDoubles("/position", frame.position.data(), {n, 3});
    f.writeDoubles("/velocity", frame.velocity.data(), {n, 3});
    f.writeDoubles("/angular_velocity", frame.angularVelocity.data(), {n, 3});
    f.writeDoubles("/radius", frame.radius.data(), {n});
    f.writeUInt64s("/id", frame.id.data(), {n});
    f.writeUInt32s("/material", frame.material.data(), {n});
    std::vector<double> speed(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double* v = &frame.velocity[3 * i];
        speed[i] = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
    f.writeDoubles("/speed", speed.data(), {n});
    const std::vector<double> noForce(frame.contactForce.empty() ? 3 * n : 0, 0.0);
    f.writeDoubles("/contact_force",
                   frame.contactForce.empty() ? noForce.data() : frame.contactForce.data(), {n, 3});
    const std::vector<std::uint32_t> noContacts(frame.coordination.empty() ? n : 0, 0u);
    f.writeUInt32s("/coordination",
                   frame.coordination.empty() ? noContacts.data() : frame.coordination.data(), {n});
    SDFDEM_ASSERT(n <= std::numeric_limits<std::uint32_t>::max(),
                  "snapshot: more particles than 32-bit connectivity can index");
    std::vector<std::uint32_t> connectivity(n);
    std::iota(connectivity.begin(), connectivity.end(), 0u);
    f.writeUInt32s("/connectivity", connectivity.data(), {n});
    f.writeStrings("/material_names", materialNames_);
    f.writeDoubles("/material_coarse_grain", materialCoarseGrain_.data(),
                   {materialCoarseGrain_.size()});
    if (frame.contacts) {
        writeSnapshotContacts(f, *frame.contacts, frame.id);
        rec.contacts = true;
        rec.pairContacts = frame.contacts->pairCount();
        rec.wallContacts = frame.contacts->wallContactCount();
    }

    compressWallVertices(f);
    for (const WallFrame& w : frame.walls) {
        f.writeDoubles("/walls/" + w.name + "/pose", w.pose.data(), {4, 4});
    }
    for (std::size_t i = 0; i < surfaces_.size(); ++i) {
        // Not a structured binding: C++17 lambdas cannot capture one (clang refuses).
        const std::string& name = surfaces_[i].first;
        const WallSurface& surface = surfaces_[i].second;
        const std::string group = "/walls/" + name;
        auto it = std::find_if(frame.walls.begin(), frame.walls.end(),
                               [&](const WallFrame& w) { return w.name == name; });
        const std::array<double, 16> pose = it != frame.walls.end() ? it->pose : kIdentityPose;
        if (it == frame.walls.end()) f.writeDoubles(group + "/pose", pose.data(), {4, 4});
        // XDMF cannot transform geometry, so moved vertices are stored — but only when the
        // pose changed: a fixed wall costs nothing per snapshot.
        if (pose != state[i].pose) {
            state[i].pose = pose;
            if (pose == kIdentityPose) {
                state[i].ref = wallsVerticesRef(name);
            } else {
                const std::vector<float> moved = transformVertices(surface.vertices, pose);
                f.writeFloats(group + "/vertices", moved.data(), {surface.vertexCount(), 3});
                state[i].ref = snapshotRelative(rec.number) + ":" + group + "/vertices";
            }
        }
        // Where to find this snapshot's vertices, for readers and for resume().
        f.writeAttribute(group, "vertices", state[i].ref);
        f.writeAttribute(group, "triangles", fmt::format("{}:/{}/triangles", kWallsFile, name));
        rec.wallRefs.push_back(state[i].ref);
    }
    f.close();
    out.commit();

    wallState_ = std::move(state);
    rec.xdmf = xdmfGrid(rec);
    records_.push_back(std::move(rec));
    writeIndex();
}

std::string SnapshotWriter::xdmfGrid(const Record& rec) const {
    const std::string file = xmlEscape(snapshotRelative(rec.number));
    const std::uint64_t n = rec.particles;
    std::string x;
    x += fmt::format(
        "      <Grid Name=\"{:06d}\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
        "        <Time Value=\"{}\"/>\n",
        rec.number, rec.time);
    auto item = [&](const std::string& dims, const char* type, int precision,
                    const std::string& ref) {
        return fmt::format(
            "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" "
            "Format=\"HDF\">{}</DataItem>",
            dims, type, precision, ref);
    };
    auto attribute = [&](const char* name, bool vector, const char* type, int precision) {
        return fmt::format(
            "          <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n"
            "            {}\n"
            "          </Attribute>\n",
            name, vector ? "Vector" : "Scalar",
            item(vector ? fmt::format("{} 3", n) : std::to_string(n), type, precision,
                 file + ":/" + name));
    };
    // No particles, no particle grid: ParaView's XDMF 2 reader fails on a 0-point geometry
    // (the Xdmf3 readers would show an empty block).
    if (n > 0) {
        // The explicit connectivity makes the Xdmf3 readers create one vertex cell per
        // particle (without it they make points only, which most filters ignore).
        x += fmt::format(
            "        <Grid Name=\"particles\" GridType=\"Uniform\">\n"
            "          <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
            "NodesPerElement=\"1\">\n"
            "            {}\n"
            "          </Topology>\n"
            "          <Geometry GeometryType=\"XYZ\">\n"
            "            {}\n"
            "          </Geometry>\n",
            n, item(std::to_string(n), "UInt", 4, file + ":/connectivity"),
            item(fmt::format("{} 3", n), "Float", 8, file + ":/position"));
        x += attribute("radius", false, "Float", 8);
        x += attribute("velocity", true, "Float", 8);
        x += attribute("angular_velocity", true, "Float", 8);
        x += attribute("speed", false, "Float", 8);
        x += attribute("contact_force", true, "Float", 8);
        x += attribute("coordination", false, "UInt", 4);
        // Int, not UInt: both ParaView readers read an 8-byte UInt as 32 bits.
        x += attribute("id", false, "Int", 8);
        x += attribute("material", false, "UInt", 4);
        x += "        </Grid>\n";
        if (rec.contacts) x += xdmfContactGrids(file, n, rec.pairContacts, rec.wallContacts);
    }
    for (std::size_t i = 0; i < surfaces_.size(); ++i) {
        const auto& [name, surface] = surfaces_[i];
        // An empty surface (a grid with no zero crossing) would be a grid ParaView rejects.
        if (surface.triangleCount() == 0) continue;
        x += fmt::format(
            "        <Grid Name=\"{}\" GridType=\"Uniform\">\n"
            "          <Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\">\n"
            "            {}\n"
            "          </Topology>\n"
            "          <Geometry GeometryType=\"XYZ\">\n"
            "            {}\n"
            "          </Geometry>\n"
            "        </Grid>\n",
            xmlEscape(name), surface.triangleCount(),
            item(fmt::format("{} 3", surface.triangleCount()), "UInt", 4,
                 xmlEscape(fmt::format("{}:/{}/triangles", kWallsFile, name))),
            item(fmt::format("{} 3", surface.vertexCount()), "Float", 4,
                 xmlEscape(rec.wallRefs[i])));
    }
    x += "      </Grid>\n";
    return x;
}

void SnapshotWriter::writeIndex() const {
    {
        AtomicFile out(dir_ / kIndexFile);
        Hdf5File f = Hdf5File::create(out.tempPath());
        writeBuildAttributes(f);
        std::vector<double> time;
        std::vector<std::uint64_t> step, particles;
        for (const Record& r : records_) {
            // Relative target: HDF5 looks for it next to snapshots.h5 first.
            f.createExternalLink(fmt::format("/snapshot_{:06d}", r.number),
                                 snapshotRelative(r.number), "/");
            time.push_back(r.time);
            step.push_back(r.step);
            particles.push_back(r.particles);
        }
        f.writeDoubles("/time", time.data(), {time.size()});
        f.writeUInt64s("/step", step.data(), {step.size()});
        f.writeUInt64s("/particle_count", particles.data(), {particles.size()});
        f.writeStrings("/material_names", materialNames_);
        f.writeDoubles("/material_coarse_grain", materialCoarseGrain_.data(),
                       {materialCoarseGrain_.size()});
        f.close();
        out.commit();
    }
    AtomicFile out(dir_ / kXdmfFile);
    std::string xml =
        "<?xml version=\"1.0\" ?>\n"
        "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
        "<Xdmf Version=\"2.0\">\n"
        "  <Domain>\n"
        "    <Grid Name=\"snapshots\" GridType=\"Collection\" "
        "CollectionType=\"Temporal\">\n";
    for (const Record& r : records_) xml += r.xdmf;
    xml +=
        "    </Grid>\n"
        "  </Domain>\n"
        "</Xdmf>\n";
    out.write(xml);
    out.commit();
}

}  // namespace sdfdem
