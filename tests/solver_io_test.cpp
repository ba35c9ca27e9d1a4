// Tests of sdfdem_solver_io: the HDF5 layer, wall surfaces and the snapshot series.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <openvdb/tools/LevelSetSphere.h>

#include "core/error.h"
#include "core/sha256.h"
#include "sdfgrid/grid_io.h"
#include "solver/output/hdf5_file.h"
#include "solver/output/series_file.h"
#include "solver/output/snapshot_file.h"
#include "solver/output/wall_surface.h"

namespace sdfdem {
namespace {
namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class TempDir {
  public:
    TempDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ = fs::temp_directory_path() / fmt::format("sdfdem_io_{}_{}_{}", ::getpid(),
                                                        info->test_suite_name(), info->name());
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    const fs::path& path() const { return path_; }
    fs::path operator/(const std::string& name) const { return path_ / name; }

  private:
    fs::path path_;
};

// Runs `f` and returns the InputError's message; fails the test if nothing is thrown.
template <typename F>
std::string inputErrorOf(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected an InputError";
    return {};
}

// ---- Hdf5File ------------------------------------------------------------------------------

TEST(Hdf5File, RoundTripsEveryTypeWithShapes) {
    TempDir dir;
    const std::vector<double> d = {1.5, -2.25, 3e-300, 4e300, 0.0, -0.0};
    const std::vector<float> f = {1.5f, -2.0f, 3.25f, 1e-30f};
    const std::vector<std::int64_t> i64 = {std::numeric_limits<std::int64_t>::min(), -1, 0,
                                           std::numeric_limits<std::int64_t>::max()};
    const std::vector<std::uint64_t> u64 = {0, 1, std::numeric_limits<std::uint64_t>::max()};
    const std::vector<std::uint32_t> u32 = {7, 0, 4294967295u};
    const std::vector<std::uint8_t> u8 = {0, 1, 2, 255, 128};
    const std::vector<std::string> s = {"steel", "", "a longer name with spaces"};
    const double scalar = 42.5;
    {
        Hdf5File file = Hdf5File::create(dir / "all.h5");
        file.writeDoubles("/d", d.data(), {2, 3});
        file.writeFloats("f", f.data(), {4});  // relative to the root
        file.writeInt64s("/i64", i64.data(), {2, 2});
        file.writeUInt64s("/u64", u64.data(), {3});
        file.writeUInt32s("/u32", u32.data(), {1, 1, 3});
        file.writeUInt8s("/u8", u8.data(), {5});
        file.writeStrings("/s", s);
        file.writeDoubles("/scalar", &scalar, {});
        file.close();
        EXPECT_FALSE(file.isOpen());
    }
    const Hdf5File file = Hdf5File::openReadOnly(dir / "all.h5");
    Hdf5Shape shape;
    EXPECT_EQ(file.readDoubles("/d", &shape), d);
    EXPECT_EQ(shape, (Hdf5Shape{2, 3}));
    EXPECT_TRUE(std::signbit(file.readDoubles("/d")[5]));  // bit-exact, -0 included
    EXPECT_EQ(file.readFloats("/f", &shape), f);
    EXPECT_EQ(shape, (Hdf5Shape{4}));
    EXPECT_EQ(file.readInt64s("/i64", &shape), i64);
    EXPECT_EQ(shape, (Hdf5Shape{2, 2}));
    EXPECT_EQ(file.readUInt64s("/u64", &shape), u64);
    EXPECT_EQ(shape, (Hdf5Shape{3}));
    EXPECT_EQ(file.readUInt32s("/u32", &shape), u32);
    EXPECT_EQ(shape, (Hdf5Shape{1, 1, 3}));
    EXPECT_EQ(file.readUInt8s("/u8", &shape), u8);
    EXPECT_EQ(shape, (Hdf5Shape{5}));
    EXPECT_EQ(file.readStrings("/s"), s);
    EXPECT_EQ(file.readDoubles("/scalar", &shape), std::vector<double>{42.5});
    EXPECT_TRUE(shape.empty());
    EXPECT_EQ(file.datasetShape("/u32"), (Hdf5Shape{1, 1, 3}));
    // Conversions within a kind are HDF5's: float32 → double, uint32 → uint64.
    EXPECT_EQ(file.readDoubles("/f"), std::vector<double>(f.begin(), f.end()));
    EXPECT_EQ(file.readUInt64s("/u32"), std::vector<std::uint64_t>(u32.begin(), u32.end()));
}

TEST(Hdf5File, ZeroLengthDatasets) {
    TempDir dir;
    {
        Hdf5File file = Hdf5File::create(dir / "empty.h5");
        file.writeDoubles("/particles/position", nullptr, {0, 3});
        file.writeFloats("/f", nullptr, {0});
        file.writeInt64s("/i64", nullptr, {0});
        file.writeUInt64s("/u64", nullptr, {0});
        file.writeUInt32s("/u32", nullptr, {0, 3});
        file.writeUInt8s("/u8", nullptr, {0});
        file.writeStrings("/s", {});
        file.close();
    }
    const Hdf5File file = Hdf5File::openReadOnly(dir / "empty.h5");
    Hdf5Shape shape;
    EXPECT_TRUE(file.readDoubles("/particles/position", &shape).empty());
    EXPECT_EQ(shape, (Hdf5Shape{0, 3}));
    EXPECT_TRUE(file.readFloats("/f", &shape).empty());
    EXPECT_EQ(shape, (Hdf5Shape{0}));
    EXPECT_TRUE(file.readInt64s("/i64").empty());
    EXPECT_TRUE(file.readUInt64s("/u64").empty());
    EXPECT_TRUE(file.readUInt32s("/u32", &shape).empty());
    EXPECT_EQ(shape, (Hdf5Shape{0, 3}));
    EXPECT_TRUE(file.readUInt8s("/u8").empty());
    EXPECT_TRUE(file.readStrings("/s").empty());
}

TEST(Hdf5File, NestedGroupsExistsAndChildren) {
    TempDir dir;
    Hdf5File file = Hdf5File::create(dir / "groups.h5");
    const double one = 1;
    file.writeDoubles("/a/b/c", &one, {1});
    file.writeDoubles("/a/b/alpha", &one, {1});
    file.writeDoubles("/a/zeta", &one, {1});
    file.writeDoubles("/top", &one, {1});
    EXPECT_TRUE(file.exists("/"));
    EXPECT_TRUE(file.exists("/a"));
    EXPECT_TRUE(file.exists("/a/b"));
    EXPECT_TRUE(file.exists("/a/b/c"));
    EXPECT_TRUE(file.exists("a/b/c/"));
    EXPECT_FALSE(file.exists("/a/x"));
    EXPECT_FALSE(file.exists("/x/y/z"));  // missing intermediate groups are "no", not errors
    EXPECT_EQ(file.children("/"), (std::vector<std::string>{"a", "top"}));
    EXPECT_EQ(file.children("/a"), (std::vector<std::string>{"b", "zeta"}));
    EXPECT_EQ(file.children("/a/b"), (std::vector<std::string>{"alpha", "c"}));
    const std::string msg = inputErrorOf([&] { file.children("/nope"); });
    EXPECT_NE(msg.find("groups.h5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("/nope"), std::string::npos) << msg;
    EXPECT_THROW(file.children("/top"), InputError);  // a dataset is not a group
}

TEST(Hdf5File, ReplacingADatasetAndOpenReadWrite) {
    TempDir dir;
    const std::vector<double> first = {1, 2, 3}, second = {9, 8};
    {
        Hdf5File file = Hdf5File::create(dir / "rw.h5");
        file.writeDoubles("/x", first.data(), {3});
        file.close();
    }
    {
        Hdf5File file = Hdf5File::openReadWrite(dir / "rw.h5");
        EXPECT_EQ(file.readDoubles("/x"), first);
        file.writeDoubles("/x", second.data(), {2});
        file.writeDoubles("/g/y", first.data(), {1, 3});
        file.close();
    }
    const Hdf5File file = Hdf5File::openReadOnly(dir / "rw.h5");
    EXPECT_EQ(file.readDoubles("/x"), second);
    EXPECT_EQ(file.readDoubles("/g/y"), first);
}

TEST(Hdf5File, Attributes) {
    TempDir dir;
    {
        Hdf5File file = Hdf5File::create(dir / "attr.h5");
        const double v = 1;
        file.writeDoubles("/data", &v, {1});
        file.writeAttribute("/", "time", 0.125);
        file.writeAttribute("/", "step", std::uint64_t{18446744073709551615u} / 2);
        file.writeAttribute("/", "count", std::int64_t{-7});
        file.writeAttribute("/", "three", 3);
        file.writeAttribute("/", "name", "die filling");
        file.writeAttribute("/", "empty", std::string());
        file.writeAttribute("/data", "unit", "m");
        file.writeAttribute("/new/group", "made", 1.0);  // created on demand
        file.writeAttribute("/", "time", 0.25);          // replaced
        file.close();
    }
    const Hdf5File file = Hdf5File::openReadOnly(dir / "attr.h5");
    EXPECT_EQ(file.readAttributeDouble("/", "time"), 0.25);
    EXPECT_EQ(file.readAttributeInt("/", "step"), 9223372036854775807);
    EXPECT_EQ(file.readAttributeInt("/", "count"), -7);
    EXPECT_EQ(file.readAttributeInt("/", "three"), 3);
    EXPECT_EQ(file.readAttributeString("/", "name"), "die filling");
    EXPECT_EQ(file.readAttributeString("/", "empty"), "");
    EXPECT_EQ(file.readAttributeString("/data", "unit"), "m");
    EXPECT_EQ(file.readAttributeDouble("/new/group", "made"), 1.0);
    EXPECT_TRUE(file.hasAttribute("/", "time"));
    EXPECT_FALSE(file.hasAttribute("/", "nope"));
    EXPECT_FALSE(file.hasAttribute("/missing", "time"));

    std::string msg = inputErrorOf([&] { file.readAttributeDouble("/data", "nope"); });
    EXPECT_NE(msg.find("attr.h5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("/data @nope"), std::string::npos) << msg;
    EXPECT_THROW(file.readAttributeInt("/", "time"), InputError);     // a double
    EXPECT_THROW(file.readAttributeDouble("/", "name"), InputError);  // a string
    EXPECT_THROW(file.readAttributeString("/", "count"), InputError);
}

TEST(Hdf5File, ErrorsNameFileAndObject) {
    TempDir dir;
    {
        Hdf5File file = Hdf5File::create(dir / "one.h5");
        const double v = 1;
        file.writeDoubles("/group/value", &v, {1});
        file.close();
    }
    const Hdf5File file = Hdf5File::openReadOnly(dir / "one.h5");
    std::string msg = inputErrorOf([&] { file.readDoubles("/group/missing"); });
    EXPECT_NE(msg.find((dir / "one.h5").string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("/group/missing"), std::string::npos) << msg;
    msg = inputErrorOf([&] { file.readUInt32s("/group/value"); });  // doubles, not integers
    EXPECT_NE(msg.find("/group/value"), std::string::npos) << msg;
    msg = inputErrorOf([&] { file.readDoubles("/group"); });  // a group, not a dataset
    EXPECT_NE(msg.find("/group"), std::string::npos) << msg;
    msg = inputErrorOf([&] { file.readStrings("/group/value"); });
    EXPECT_NE(msg.find("/group/value"), std::string::npos) << msg;

    {
        std::ofstream text(dir / "notes.h5");
        text << "this is not HDF5\n";
    }
    msg = inputErrorOf([&] { Hdf5File::openReadOnly(dir / "notes.h5"); });
    EXPECT_NE(msg.find("notes.h5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("not an HDF5 file"), std::string::npos) << msg;
    msg = inputErrorOf([&] { Hdf5File::openReadWrite(dir / "absent.h5"); });
    EXPECT_NE(msg.find("absent.h5"), std::string::npos) << msg;
    msg = inputErrorOf([&] { Hdf5File::create(dir / "no-such-dir" / "x.h5"); });
    EXPECT_NE(msg.find("x.h5"), std::string::npos) << msg;

    // A truncated file (a crash mid-write without AtomicFile) is refused, not misread.
    {
        std::ifstream in(dir / "one.h5", std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::ofstream out(dir / "cut.h5", std::ios::binary);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
    }
    EXPECT_THROW(
        {
            const Hdf5File cut = Hdf5File::openReadOnly(dir / "cut.h5");
            cut.readDoubles("/group/value");
        },
        InputError);
}

// Every file sdfdem writes carries the SHA-256 of its bytes in HDF5's user block. A file
// changed after it was written, or one without the checksum, is refused before HDF5 reads it
// (HDF5 1.10 can crash on damaged metadata); one changed through openReadWrite gets the
// checksum of its new bytes.
TEST(Hdf5File, AFileDamagedAfterItWasWrittenIsRefusedByItsChecksum) {
    const TempDir dir;
    const auto slurp = [](const fs::path& path) {
        std::ifstream in(path, std::ios::binary);
        return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    };
    const std::vector<double> values = {1, 2, 3, 4};
    {
        Hdf5File f = Hdf5File::create(dir / "ok.h5");
        f.writeDoubles("/values", values.data(), {4});
        f.close();
    }
    std::string bytes = slurp(dir / "ok.h5");
    ASSERT_EQ(bytes.compare(0, 14, "sdfdem-sha256 "), 0);
    EXPECT_EQ(bytes.substr(14, 64), sha256Hex(bytes.substr(512)));
    EXPECT_EQ(Hdf5File::openReadOnly(dir / "ok.h5").readDoubles("/values"), values);

    const auto damaged = [&](const std::string& name, const std::string& content) {
        std::ofstream(dir / name, std::ios::binary) << content;
        try {
            Hdf5File::openReadOnly(dir / name);
        } catch (const FileError& e) {
            return std::string(e.what());
        }
        return std::string("opened");
    };
    std::string flipped = bytes;
    flipped[flipped.size() - 1] ^= 0x40;
    EXPECT_NE(damaged("flipped.h5", flipped).find("flipped.h5' is damaged"), std::string::npos);
    EXPECT_NE(damaged("cut.h5", bytes.substr(0, bytes.size() - 100)).find("is damaged"),
              std::string::npos);

    {
        Hdf5File f = Hdf5File::openReadWrite(dir / "ok.h5");
        f.writeDoubles("/more", values.data(), {4});
        f.close();
    }
    const std::string changed = slurp(dir / "ok.h5");
    EXPECT_EQ(changed.substr(14, 64), sha256Hex(changed.substr(512)));
    EXPECT_NE(changed.substr(512), bytes.substr(512));
    EXPECT_EQ(Hdf5File::openReadOnly(dir / "ok.h5").readDoubles("/more"), values);

    std::string untagged = bytes;
    untagged[5] = '`';  // "sdfde`-sha256": the fuzzer's way past a check that is optional
    EXPECT_NE(damaged("untagged.h5", untagged).find("untagged.h5' has no sdfdem checksum"),
              std::string::npos);
}

// Every write to /dev/full fails (ENOSPC). Wherever HDF5 notices — creating, writing or
// flushing at close — it is an output that cannot be written (FileError, exit 2), not bad
// data (exit 1).
TEST(Hdf5File, AFullDiskIsAFileErrorNotBadData) {
    bool fileError = false;
    try {
        Hdf5File f = Hdf5File::create("/dev/full");
        const std::vector<double> values(100000, 1.0);
        f.writeDoubles("/x", values.data(), {values.size()});
        f.writeAttribute("/", "time", 0.5);
        f.close();
    } catch (const FileError&) {
        fileError = true;
    } catch (const InputError& e) {
        ADD_FAILURE() << "a full disk reported as bad data: " << e.what();
    }
    EXPECT_TRUE(fileError);
}

// series.csv is appended as the run goes; a row the disk did not take stops the run.
TEST(SeriesFile, AFullDiskIsAFileError) {
    EXPECT_THROW(SeriesFile::create("/dev/full", ""), FileError);
}

TEST(Hdf5File, MoveOnlyAndClosedFile) {
    TempDir dir;
    Hdf5File a = Hdf5File::create(dir / "m.h5");
    Hdf5File b = std::move(a);
    EXPECT_FALSE(a.isOpen());  // NOLINT(bugprone-use-after-move): the moved-from state is defined
    EXPECT_TRUE(b.isOpen());
    const double v = 2;
    b.writeDoubles("/v", &v, {1});
    b.close();
    b.close();  // idempotent
    const std::string msg = inputErrorOf([&] { b.readDoubles("/v"); });
    EXPECT_NE(msg.find("closed"), std::string::npos) << msg;
    static_assert(!std::is_copy_constructible_v<Hdf5File>);
}

TEST(Hdf5File, ExternalLinksResolveNextToTheLinkingFile) {
    TempDir dir;
    fs::create_directories(dir / "sub");
    const std::vector<double> values = {1, 2, 3, 4, 5, 6};
    {
        Hdf5File target = Hdf5File::create(dir / "sub" / "target.h5");
        target.writeDoubles("/inner/values", values.data(), {3, 2});
        target.close();
        Hdf5File index = Hdf5File::create(dir / "index.h5");
        index.createExternalLink("/links/first", "sub/target.h5", "/");
        index.createExternalLink("/dangling", "sub/missing.h5", "/");
        index.close();
    }
    // From another working directory: the relative target is found next to index.h5.
    const fs::path cwd = fs::current_path();
    fs::current_path("/");
    {
        const Hdf5File index = Hdf5File::openReadOnly(dir / "index.h5");
        Hdf5Shape shape;
        EXPECT_EQ(index.readDoubles("/links/first/inner/values", &shape), values);
        EXPECT_EQ(shape, (Hdf5Shape{3, 2}));
        EXPECT_TRUE(index.exists("/links/first/inner"));
        EXPECT_EQ(index.children("/"), (std::vector<std::string>{"dangling", "links"}));
        EXPECT_FALSE(index.exists("/dangling"));
        EXPECT_THROW(index.readDoubles("/dangling/x"), InputError);
    }
    fs::current_path(cwd);
}

// ---- wall surfaces -------------------------------------------------------------------------

double signedVolume(const WallSurface& s) {
    double v = 0;
    for (std::size_t t = 0; t < s.triangles.size(); t += 3) {
        const float* a = &s.vertices[3 * s.triangles[t]];
        const float* b = &s.vertices[3 * s.triangles[t + 1]];
        const float* c = &s.vertices[3 * s.triangles[t + 2]];
        // a · (b × c) / 6: the signed volume of the tetrahedron (origin, a, b, c)
        v += (double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) +
              double(a[1]) * (double(b[2]) * c[0] - double(b[0]) * c[2]) +
              double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0])) /
             6.0;
    }
    return v;
}

// How a dataset is stored, read with the HDF5 C API directly (not through Hdf5File): chunked or
// contiguous, its filters in pipeline order, and the rows per chunk.
struct DatasetStorage {
    bool chunked = false;
    std::vector<H5Z_filter_t> filters;
    hsize_t chunkRows = 0;
};

DatasetStorage storageOf(const fs::path& file, const std::string& dataset) {
    DatasetStorage st;
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    EXPECT_GE(f, 0) << file;
    const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
    EXPECT_GE(d, 0) << file << ":" << dataset;
    const hid_t dcpl = H5Dget_create_plist(d);
    st.chunked = H5Pget_layout(dcpl) == H5D_CHUNKED;
    if (st.chunked) {
        hsize_t dims[8] = {};
        H5Pget_chunk(dcpl, 8, dims);
        st.chunkRows = dims[0];
    }
    for (int k = 0; k < H5Pget_nfilters(dcpl); ++k) {
        unsigned flags = 0;
        std::size_t n = 0;
        st.filters.push_back(H5Pget_filter2(dcpl, k, &flags, &n, nullptr, 0, nullptr, nullptr));
    }
    H5Pclose(dcpl);
    H5Dclose(d);
    H5Fclose(f);
    return st;
}

// With compression on, a dataset of at least minRows rows is chunked, shuffled and deflated,
// reads back bit for bit, and makes a smaller file (even of doubles whose mantissas look
// random, as particle positions do: shuffling lets deflate squeeze their sign and exponent
// bytes); smaller datasets, scalars and empty ones stay contiguous.
TEST(Hdf5File, CompressedDatasetsAreChunkedShuffledAndReadBackExactly) {
    TempDir dir;
    std::vector<double> smooth(3 * 20000);
    for (std::size_t i = 0; i < smooth.size(); ++i) smooth[i] = 1e-3 * std::sin(1e-3 * double(i));
    const std::vector<float> small(3 * 499, 0.5f);
    {
        Hdf5File f = Hdf5File::create(dir / "c.h5");
        f.setCompression(1, 500);
        f.writeDoubles("/smooth", smooth.data(), {20000, 3});
        f.writeFloats("/small", small.data(), {499, 3});
        f.writeDoubles("/none", nullptr, {0, 3});
        f.writeDoubles("/scalar", smooth.data(), {});
        f.close();
        Hdf5File g = Hdf5File::create(dir / "plain.h5");
        g.writeDoubles("/smooth", smooth.data(), {20000, 3});
        g.writeFloats("/small", small.data(), {499, 3});
        g.close();
    }
    const DatasetStorage st = storageOf(dir / "c.h5", "/smooth");
    EXPECT_TRUE(st.chunked);
    EXPECT_EQ(st.filters, (std::vector<H5Z_filter_t>{H5Z_FILTER_SHUFFLE, H5Z_FILTER_DEFLATE}));
    EXPECT_EQ(st.chunkRows, 20000u);  // 20000 rows of 24 bytes fit one 1 MiB chunk
    EXPECT_FALSE(storageOf(dir / "c.h5", "/small").chunked);
    EXPECT_FALSE(storageOf(dir / "c.h5", "/none").chunked);
    EXPECT_FALSE(storageOf(dir / "c.h5", "/scalar").chunked);
    EXPECT_FALSE(storageOf(dir / "plain.h5", "/smooth").chunked);

    const Hdf5File r = Hdf5File::openReadOnly(dir / "c.h5");
    Hdf5Shape shape;
    EXPECT_EQ(r.readDoubles("/smooth", &shape), smooth);
    EXPECT_EQ(shape, (Hdf5Shape{20000, 3}));
    EXPECT_EQ(r.readFloats("/small"), small);
    EXPECT_LT(fs::file_size(dir / "c.h5"), 0.9 * double(fs::file_size(dir / "plain.h5")));
}

// A dataset larger than a chunk is split into whole rows of about 1 MiB.
TEST(Hdf5File, LargeDatasetsAreSplitIntoChunksOfWholeRows) {
    TempDir dir;
    std::vector<std::uint64_t> ids(200000);
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = 7 * i;
    {
        Hdf5File f = Hdf5File::create(dir / "ids.h5");
        f.setCompression(6);
        f.writeUInt64s("/id", ids.data(), {ids.size()});
        f.close();
    }
    EXPECT_EQ(storageOf(dir / "ids.h5", "/id").chunkRows, (1u << 20) / 8);
    EXPECT_EQ(Hdf5File::openReadOnly(dir / "ids.h5").readUInt64s("/id"), ids);
}

struct SphereCase {
    double radius = 0.01;   // 1 cm
    double voxel = 0.0005;  // 20 voxels per radius, like a coarse die grid
    openvdb::Vec3f center{0.0012f, -0.0031f, 0.0207f};
    openvdb::FloatGrid::Ptr grid() const {
        initializeOpenVdb();
        return openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
            static_cast<float>(radius), center, static_cast<float>(voxel), 3.0f);
    }
};

TEST(WallSurface, SphereVerticesLieOnTheSphereAndNormalsPointOutward) {
    const SphereCase c;
    const WallSurface s = extractWallSurface(*c.grid());
    ASSERT_GT(s.triangleCount(), 1000u);
    ASSERT_EQ(s.vertices.size() % 3, 0u);
    for (std::uint32_t i : s.triangles) ASSERT_LT(i, s.vertexCount());
    // Each vertex is the mean of the edge crossings of its voxel (dual contouring). A crossing
    // found by linear interpolation of the exact distance along an edge of length h is off by
    // at most h²/(8R) (the distance's curvature is 1/R); the mean of points on the sphere within
    // a voxel (diameter √3 h) lies below the sphere by at most the sagitta 3h²/(8R). Hence
    // |‖v − c‖ − R| ≤ h²/(2R): 0.025 voxel here, plus float rounding.
    const double bound = c.voxel * c.voxel / (2 * c.radius) + 1e-6 * c.radius;
    double worst = 0;
    for (std::size_t i = 0; i < s.vertices.size(); i += 3) {
        const double dx = s.vertices[i] - c.center[0], dy = s.vertices[i + 1] - c.center[1],
                     dz = s.vertices[i + 2] - c.center[2];
        worst = std::max(worst, std::fabs(std::sqrt(dx * dx + dy * dy + dz * dz) - c.radius));
    }
    EXPECT_LT(worst, bound) << "worst " << worst / c.voxel << " voxel";
    // Outward normals (into φ > 0) make the enclosed volume positive; the inscribed polyhedron
    // loses about 3·(h²/(2R) + h²/(8R))/R ≈ 0.5 % of the sphere's volume.
    const double sphere = 4.0 / 3.0 * M_PI * std::pow(c.radius, 3);
    EXPECT_NEAR(signedVolume(s) / sphere, 1.0, 0.01);
}

TEST(WallSurface, CavityNormalsPointIntoTheCavity) {
    // A die cavity: free space (φ > 0) inside the sphere, wall material outside.
    const SphereCase c;
    openvdb::FloatGrid::Ptr grid = c.grid();
    const float background = grid->background();
    for (auto it = grid->beginValueAll(); it; ++it) it.setValue(-*it);
    grid->tree().root().setBackground(-background, /*updateChildNodes=*/false);
    const WallSurface s = extractWallSurface(*grid);
    ASSERT_GT(s.triangleCount(), 1000u);
    const double sphere = 4.0 / 3.0 * M_PI * std::pow(c.radius, 3);
    EXPECT_NEAR(signedVolume(s) / sphere, -1.0, 0.01);
}

TEST(WallSurface, AdaptivityMakesFewerTrianglesOfTheSameOrientation) {
    const SphereCase c;
    openvdb::FloatGrid::Ptr grid = c.grid();
    const WallSurface fine = extractWallSurface(*grid, 0.0);
    const WallSurface coarse = extractWallSurface(*grid, 0.5);
    EXPECT_LT(coarse.triangleCount(), fine.triangleCount());
    const double sphere = 4.0 / 3.0 * M_PI * std::pow(c.radius, 3);
    // Larger flat triangles cut deeper into a surface this curved (8 % at 0.5), but the
    // orientation must stay outward.
    EXPECT_GT(signedVolume(coarse) / sphere, 0.85);
    EXPECT_LT(signedVolume(coarse) / sphere, 1.0);
}

TEST(WallSurface, EmptyGridGivesAnEmptySurface) {
    initializeOpenVdb();
    const openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(1.0f);
    const WallSurface s = extractWallSurface(*grid);
    EXPECT_EQ(s.vertexCount(), 0u);
    EXPECT_EQ(s.triangleCount(), 0u);
}

TEST(WallSurface, PlaneSquareFacesAlongTheNormal) {
    const std::array<double, 3> point = {0.1, -0.2, 0.3};
    for (const std::array<double, 3>& normal :
         {std::array<double, 3>{0, 0, 2}, std::array<double, 3>{0, -1, 0},
          std::array<double, 3>{1, 2, -3}}) {
        const double halfSize = 0.05;
        const WallSurface s = planeSurface(point, normal, halfSize);
        ASSERT_EQ(s.vertexCount(), 4u);
        ASSERT_EQ(s.triangleCount(), 2u);
        const double len =
            std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
        double area[3] = {0, 0, 0};
        for (std::size_t t = 0; t < 6; t += 3) {
            const float* a = &s.vertices[3 * s.triangles[t]];
            const float* b = &s.vertices[3 * s.triangles[t + 1]];
            const float* cc = &s.vertices[3 * s.triangles[t + 2]];
            const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
            const double w[3] = {cc[0] - a[0], cc[1] - a[1], cc[2] - a[2]};
            area[0] += 0.5 * (u[1] * w[2] - u[2] * w[1]);
            area[1] += 0.5 * (u[2] * w[0] - u[0] * w[2]);
            area[2] += 0.5 * (u[0] * w[1] - u[1] * w[0]);
        }
        // The area vector is the square's area along the unit normal.
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(area[k], 4 * halfSize * halfSize * normal[k] / len, 1e-8);
        }
        for (std::size_t i = 0; i < 12; i += 3) {
            double along = 0, dist2 = 0;
            for (int k = 0; k < 3; ++k) {
                const double d = s.vertices[i + k] - point[k];
                along += d * normal[k] / len;
                dist2 += d * d;
            }
            EXPECT_NEAR(along, 0, 1e-7);                                     // in the plane
            EXPECT_NEAR(std::sqrt(dist2), halfSize * std::sqrt(2.0), 1e-7);  // at the corners
        }
    }
}

// ---- snapshots -----------------------------------------------------------------------------

SnapshotFrame makeFrame(double time, std::uint64_t step, std::size_t n) {
    SnapshotFrame f;
    f.time = time;
    f.step = step;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = double(i) + time;
        f.position.insert(f.position.end(), {x, 2 * x, -x});
        const double k = double(i + 1);
        f.velocity.insert(f.velocity.end(), {3.0 * k, 4.0 * k, 12.0 * k});  // |v| = 13 k
        f.angularVelocity.insert(f.angularVelocity.end(), {0.0, 1.0, x});
        f.radius.push_back(0.001 * double(i + 1));
        f.id.push_back(1000 + i);
        f.material.push_back(static_cast<std::uint32_t>(i % 2));
    }
    return f;
}

std::array<double, 16> translation(double x, double y, double z) {
    std::array<double, 16> p = kIdentityPose;
    p[3] = x;
    p[7] = y;
    p[11] = z;
    return p;
}

NamedWallSurfaces testWalls() {
    return {{"die", planeSurface({0, 0, 0}, {0, 0, 1}, 0.05)},
            {"punch", planeSurface({0, 0, 0.02}, {0, 0, -1}, 0.01)}};
}

std::string readText(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Well-formed XML, in the subset we write: every element closed in order.
void expectWellFormed(const std::string& xml) {
    std::vector<std::string> open;
    std::size_t pos = 0;
    while ((pos = xml.find('<', pos)) != std::string::npos) {
        const std::size_t end = xml.find('>', pos);
        ASSERT_NE(end, std::string::npos);
        const std::string tag = xml.substr(pos + 1, end - pos - 1);
        pos = end + 1;
        if (tag[0] == '?' || tag[0] == '!') continue;
        if (tag[0] == '/') {
            ASSERT_FALSE(open.empty()) << tag;
            ASSERT_EQ(open.back(), tag.substr(1));
            open.pop_back();
        } else if (tag.back() != '/') {
            open.push_back(tag.substr(0, tag.find(' ')));
        }
    }
    EXPECT_TRUE(open.empty());
}

// Every <DataItem Dimensions="..." ...>file:/path</DataItem> names an existing dataset of
// that shape, in a file given relative to the XDMF file's directory. Returns the references.
std::vector<std::string> expectDataItemsExist(const fs::path& dir, const std::string& xml) {
    // By hand rather than std::regex, which trips GCC 12's -Wmaybe-uninitialized under ASan.
    std::vector<std::string> refs;
    const std::string open = "<DataItem Dimensions=\"", close = "</DataItem>";
    for (std::size_t p = xml.find(open); p != std::string::npos; p = xml.find(open, p + 1)) {
        const std::size_t dimsEnd = xml.find('"', p + open.size());
        const std::size_t textBegin = xml.find('>', p) + 1;
        const std::size_t textEnd = xml.find(close, textBegin);
        EXPECT_TRUE(dimsEnd != std::string::npos && textEnd != std::string::npos);
        const std::string ref = xml.substr(textBegin, textEnd - textBegin);
        refs.push_back(ref);
        const std::size_t colon = ref.find(':');
        EXPECT_NE(colon, std::string::npos) << ref;
        const fs::path file = ref.substr(0, colon);
        EXPECT_TRUE(file.is_relative()) << ref;
        const Hdf5File h5 = Hdf5File::openReadOnly(dir / file);
        const std::string path = ref.substr(colon + 1);
        EXPECT_TRUE(h5.exists(path)) << ref;
        Hdf5Shape want;
        std::istringstream dims(xml.substr(p + open.size(), dimsEnd - p - open.size()));
        for (std::uint64_t d; dims >> d;) want.push_back(d);
        EXPECT_EQ(h5.datasetShape(path), want) << ref;
    }
    return refs;
}

std::size_t countOf(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) {
        ++n;
    }
    return n;
}

void expectNoTemporaries(const fs::path& dir) {
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    }
}

// Three frames: 3, 0 and 5 particles; "die" fixed, "punch" moved (then still, then moved
// again), "shoe" with a pose but no surface.
void writeThreeFrames(SnapshotWriter& out) {
    SnapshotFrame a = makeFrame(0.0, 0, 3);
    a.walls = {
        {"die", kIdentityPose}, {"punch", translation(0, 0, 0.01)}, {"shoe", translation(1, 0, 0)}};
    out.write(a);
    SnapshotFrame b = makeFrame(0.5, 100, 0);
    b.walls = {{"punch", translation(0, 0, 0.01)}, {"shoe", translation(2, 0, 0)}};
    out.write(b);
    SnapshotFrame c = makeFrame(1.0, 200, 5);
    c.walls = {{"die", kIdentityPose}, {"punch", translation(0, 0, 0.005)}};
    out.write(c);
}

// Each write leaves one snapshot file, named by its number, and nothing half-written.
TEST(SnapshotWriter, WritesOneFilePerFrameAndNoTemporaries) {
    TempDir dir;
    SnapshotWriter out(dir.path(), testWalls(), {"steel", "glass"});
    EXPECT_EQ(out.count(), 0u);
    writeThreeFrames(out);
    EXPECT_EQ(out.count(), 3u);

    // The snapshot files.
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_TRUE(fs::exists(SnapshotWriter::snapshotPath(dir.path(), k))) << k;
    }
    EXPECT_EQ(SnapshotWriter::snapshotPath(dir.path(), 2), dir / "snapshots/000002.h5");
    expectNoTemporaries(dir.path());
}

// writeThreeFrames() into a fresh directory, the writer kept open while a test reads back one
// of the files it wrote.
class ThreeSnapshots : public ::testing::Test {
  protected:
    void SetUp() override {
        // glass as a coarse-grained powder: each parcel stands for 2.5³ particles.
        out_.emplace(dir_.path(), testWalls(), std::vector<std::string>{"steel", "glass"},
                     std::vector<double>{1.0, 2.5});
        writeThreeFrames(*out_);
    }

    TempDir dir_;
    std::optional<SnapshotWriter> out_;
};

// walls.h5: the surfaces in their wall frames.
TEST_F(ThreeSnapshots, WallsFileHoldsTheSurfacesInTheirWallFrames) {
    const Hdf5File walls = Hdf5File::openReadOnly(dir_ / "walls.h5");
    EXPECT_EQ(walls.children("/"), (std::vector<std::string>{"die", "punch"}));
    Hdf5Shape shape;
    EXPECT_EQ(walls.readFloats("/punch/vertices", &shape), testWalls()[1].second.vertices);
    EXPECT_EQ(shape, (Hdf5Shape{4, 3}));
    EXPECT_EQ(walls.readUInt32s("/punch/triangles", &shape), testWalls()[1].second.triangles);
    EXPECT_EQ(shape, (Hdf5Shape{2, 3}));
}

// The first snapshot: every particle field, the poses, and a copy of the moved punch only.
TEST_F(ThreeSnapshots, FirstSnapshotHoldsParticlesPosesAndMovedWalls) {
    const Hdf5File s = Hdf5File::openReadOnly(dir_ / "snapshots/000000.h5");
    const SnapshotFrame a = makeFrame(0.0, 0, 3);
    EXPECT_EQ(s.readAttributeDouble("/", "time"), 0.0);
    EXPECT_EQ(s.readAttributeInt("/", "step"), 0);
    Hdf5Shape shape;
    EXPECT_EQ(s.readDoubles("/position", &shape), a.position);
    EXPECT_EQ(shape, (Hdf5Shape{3, 3}));
    EXPECT_EQ(s.readDoubles("/velocity"), a.velocity);
    EXPECT_EQ(s.readDoubles("/angular_velocity"), a.angularVelocity);
    EXPECT_EQ(s.readDoubles("/radius"), a.radius);
    EXPECT_EQ(s.readUInt64s("/id"), a.id);
    EXPECT_EQ(s.readUInt32s("/material"), a.material);
    EXPECT_EQ(s.readDoubles("/speed"), (std::vector<double>{13, 26, 39}));
    EXPECT_EQ(s.readUInt32s("/connectivity"), (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_EQ(s.readStrings("/material_names"), (std::vector<std::string>{"steel", "glass"}));
    EXPECT_EQ(s.readDoubles("/material_coarse_grain"), (std::vector<double>{1.0, 2.5}));
    const std::array<double, 16> shoe = translation(1, 0, 0);
    EXPECT_EQ(s.readDoubles("/walls/shoe/pose", &shape),
              std::vector<double>(shoe.begin(), shoe.end()));
    EXPECT_EQ(shape, (Hdf5Shape{4, 4}));
    // The fixed die is drawn from walls.h5; the moved punch from a copy in this file.
    EXPECT_FALSE(s.exists("/walls/die/vertices"));
    EXPECT_EQ(s.readAttributeString("/walls/die", "vertices"), "walls.h5:/die/vertices");
    EXPECT_EQ(s.readAttributeString("/walls/punch", "vertices"),
              "snapshots/000000.h5:/walls/punch/vertices");
    const std::vector<float> moved = s.readFloats("/walls/punch/vertices", &shape);
    EXPECT_EQ(shape, (Hdf5Shape{4, 3}));
    const std::vector<float> local = testWalls()[1].second.vertices;
    for (std::size_t i = 0; i < moved.size(); ++i) {
        EXPECT_FLOAT_EQ(moved[i], local[i] + (i % 3 == 2 ? 0.01f : 0.0f)) << i;
    }
    EXPECT_FALSE(s.exists("/walls/shoe/vertices"));
}

// No particles, an unchanged punch: nothing copied, the earlier copy referenced.
TEST_F(ThreeSnapshots, EmptySnapshotReferencesTheEarlierCopy) {
    const Hdf5File s = Hdf5File::openReadOnly(dir_ / "snapshots/000001.h5");
    Hdf5Shape shape;
    EXPECT_TRUE(s.readDoubles("/position", &shape).empty());
    EXPECT_EQ(shape, (Hdf5Shape{0, 3}));
    EXPECT_TRUE(s.readUInt64s("/id", &shape).empty());
    EXPECT_EQ(shape, (Hdf5Shape{0}));
    EXPECT_FALSE(s.exists("/walls/punch/vertices"));
    EXPECT_EQ(s.readAttributeString("/walls/punch", "vertices"),
              "snapshots/000000.h5:/walls/punch/vertices");
    // "die" was not in this frame: drawn at the identity, its pose recorded as such.
    EXPECT_EQ(s.readDoubles("/walls/die/pose"),
              std::vector<double>(kIdentityPose.begin(), kIdentityPose.end()));
}

// The punch moved again: a new copy in the third snapshot; the shoe is gone from it.
TEST_F(ThreeSnapshots, WallMovedAgainIsCopiedAgain) {
    const Hdf5File s = Hdf5File::openReadOnly(dir_ / "snapshots/000002.h5");
    EXPECT_TRUE(s.exists("/walls/punch/vertices"));
    EXPECT_EQ(s.readAttributeString("/walls/punch", "vertices"),
              "snapshots/000002.h5:/walls/punch/vertices");
    EXPECT_FALSE(s.exists("/walls/shoe"));
}

// snapshots.h5: a link per snapshot, followed from another working directory.
TEST_F(ThreeSnapshots, IndexLinksEverySnapshot) {
    const fs::path cwd = fs::current_path();
    fs::current_path("/");
    const Hdf5File index = Hdf5File::openReadOnly(dir_ / "snapshots.h5");
    EXPECT_EQ(index.children("/"),
              (std::vector<std::string>{"material_coarse_grain", "material_names", "particle_count",
                                        "snapshot_000000", "snapshot_000001", "snapshot_000002",
                                        "step", "time"}));
    EXPECT_EQ(index.readDoubles("/material_coarse_grain"), (std::vector<double>{1.0, 2.5}));
    EXPECT_EQ(index.readDoubles("/time"), (std::vector<double>{0.0, 0.5, 1.0}));
    EXPECT_EQ(index.readUInt64s("/step"), (std::vector<std::uint64_t>{0, 100, 200}));
    EXPECT_EQ(index.readUInt64s("/particle_count"), (std::vector<std::uint64_t>{3, 0, 5}));
    EXPECT_EQ(index.readAttributeDouble("/snapshot_000001", "time"), 0.5);
    EXPECT_EQ(index.readDoubles("/snapshot_000002/radius").size(), 5u);
    fs::current_path(cwd);
}

// snapshots.xdmf: well formed, three time steps, only existing datasets referenced.
TEST_F(ThreeSnapshots, XdmfReferencesOnlyExistingDatasets) {
    const std::string xml = readText(dir_ / "snapshots.xdmf");
    expectWellFormed(xml);
    EXPECT_EQ(countOf(xml, "CollectionType=\"Temporal\""), 1u);
    EXPECT_EQ(countOf(xml, "CollectionType=\"Spatial\""), 3u);
    EXPECT_NE(xml.find("<Time Value=\"0\"/>"), std::string::npos);
    EXPECT_NE(xml.find("<Time Value=\"0.5\"/>"), std::string::npos);
    EXPECT_NE(xml.find("<Time Value=\"1\"/>"), std::string::npos);
    // No particle grid for the snapshot without particles.
    EXPECT_EQ(countOf(xml, "TopologyType=\"Polyvertex\""), 2u);
    EXPECT_EQ(countOf(xml, "TopologyType=\"Triangle\""), 6u);  // die and punch, each step
    for (const char* name : {"radius", "velocity", "angular_velocity", "speed", "contact_force",
                             "coordination", "id", "material"}) {
        EXPECT_EQ(countOf(xml, fmt::format("<Attribute Name=\"{}\"", name)), 2u) << name;
    }
    const std::vector<std::string> refs = expectDataItemsExist(dir_.path(), xml);
    EXPECT_EQ(countOf(xml, ">walls.h5:/die/vertices<"), 3u);
    EXPECT_EQ(countOf(xml, ">snapshots/000000.h5:/walls/punch/vertices<"), 2u);
    EXPECT_EQ(countOf(xml, ">snapshots/000002.h5:/walls/punch/vertices<"), 1u);
    EXPECT_EQ(countOf(xml, ">snapshots/000001.h5:/position<"), 0u);
    EXPECT_EQ(countOf(xml, ">snapshots/000002.h5:/position<"), 1u);
    EXPECT_EQ(countOf(xml, ">snapshots/000002.h5:/connectivity<"), 1u);
    // 2 particle grids × (connectivity, position, 8 attributes) + 3 × 2 walls × 2 items
    EXPECT_EQ(refs.size(), 2u * 10 + 3 * 2 * 2);
}

TEST(SnapshotWriter, ResumeKeepsEarlierSnapshotsAndContinuesNumbering) {
    TempDir dir;
    {
        SnapshotWriter out(dir.path(), testWalls(), {"steel", "glass"});
        writeThreeFrames(out);
    }
    // A checkpoint at the second snapshot's time and step.
    SnapshotWriter out =
        SnapshotWriter::resume(dir.path(), 0.5, 100, testWalls(), {"steel", "glass"});
    EXPECT_EQ(out.count(), 2u);
    EXPECT_TRUE(fs::exists(dir / "snapshots/000001.h5"));
    EXPECT_FALSE(fs::exists(dir / "snapshots/000002.h5"));
    {
        const Hdf5File index = Hdf5File::openReadOnly(dir / "snapshots.h5");
        EXPECT_EQ(index.readDoubles("/time"), (std::vector<double>{0.0, 0.5}));
        EXPECT_FALSE(index.exists("/snapshot_000002"));
        const std::string xml = readText(dir / "snapshots.xdmf");
        EXPECT_EQ(countOf(xml, "CollectionType=\"Spatial\""), 2u);
        expectDataItemsExist(dir.path(), xml);
    }

    // The punch has not moved since snapshot 0: the new snapshot references that copy.
    SnapshotFrame c = makeFrame(0.75, 150, 2);
    c.walls = {{"punch", translation(0, 0, 0.01)}};
    out.write(c);
    EXPECT_EQ(out.count(), 3u);
    {
        const Hdf5File s = Hdf5File::openReadOnly(dir / "snapshots/000002.h5");
        EXPECT_EQ(s.readAttributeDouble("/", "time"), 0.75);
        EXPECT_EQ(s.readAttributeInt("/", "step"), 150);
        EXPECT_FALSE(s.exists("/walls/punch/vertices"));
        EXPECT_EQ(s.readAttributeString("/walls/punch", "vertices"),
                  "snapshots/000000.h5:/walls/punch/vertices");
    }
    const Hdf5File index = Hdf5File::openReadOnly(dir / "snapshots.h5");
    EXPECT_EQ(index.readDoubles("/time"), (std::vector<double>{0.0, 0.5, 0.75}));
    EXPECT_EQ(index.readUInt64s("/step"), (std::vector<std::uint64_t>{0, 100, 150}));
    const std::string xml = readText(dir / "snapshots.xdmf");
    expectWellFormed(xml);
    EXPECT_EQ(countOf(xml, "CollectionType=\"Spatial\""), 3u);
    EXPECT_EQ(countOf(xml, "<Time Value=\"0.75\"/>"), 1u);
    expectDataItemsExist(dir.path(), xml);
    expectNoTemporaries(dir.path());
}

// [output] contacts: the snapshot's /contacts holds the pairs and wall contacts with their
// particles' ids, the normal and tangential parts of each force, and snapshots.xdmf draws them
// (pairs as lines between the centres, wall contacts as points); a resume keeps them drawn.
TEST(SnapshotWriter, AContactDatasetIsWrittenDrawnAndKeptOnResume) {
    TempDir dir;
    SnapshotFrame frame = makeFrame(0.25, 50, 3);
    SnapshotContacts c;
    c.pairRows = {0, 1, 2, 1};
    c.pairForce = {3.0, 4.0, 0.0, 0.0, 0.0, -2.0};
    c.pairNormal = {1.0, 0.0, 0.0, 0.0, 0.0, -1.0};
    c.pairOverlap = {1e-6, 2e-6};
    c.wallRow = {2};
    c.wallIndex = {1};
    c.wallForce = {0.0, 1.0, 5.0};
    c.wallPoint = {0.5, 0.5, 0.0};
    c.wallNormal = {0.0, 0.0, 1.0};
    c.wallOverlap = {3e-6};
    c.wallNames = {"die", "punch", "shoe"};
    frame.contacts = c;
    {
        SnapshotWriter out(dir.path(), testWalls(), {"steel", "glass"});
        out.write(makeFrame(0.0, 0, 3));  // one without: no /contacts, no contact grids
        out.write(frame);
    }
    {
        const Hdf5File s = Hdf5File::openReadOnly(dir / "snapshots/000001.h5");
        EXPECT_EQ(s.readUInt32s("/contacts/pairs/particles"), c.pairRows);
        EXPECT_EQ(s.readUInt64s("/contacts/pairs/id"),
                  (std::vector<std::uint64_t>{1000, 1001, 1002, 1001}));
        EXPECT_EQ(s.readDoubles("/contacts/pairs/normal_force"), (std::vector<double>{3.0, 2.0}));
        EXPECT_EQ(s.readDoubles("/contacts/pairs/tangential_force"),
                  (std::vector<double>{4.0, 0.0}));
        EXPECT_EQ(s.readDoubles("/contacts/pairs/overlap"), c.pairOverlap);
        EXPECT_EQ(s.readUInt64s("/contacts/walls/id"), (std::vector<std::uint64_t>{1002}));
        EXPECT_EQ(s.readUInt32s("/contacts/walls/wall"), c.wallIndex);
        EXPECT_EQ(s.readStrings("/contacts/walls/wall_names"), c.wallNames);
        EXPECT_EQ(s.readDoubles("/contacts/walls/normal_force"), (std::vector<double>{5.0}));
        EXPECT_EQ(s.readDoubles("/contacts/walls/tangential_force"), (std::vector<double>{1.0}));
        EXPECT_EQ(s.readDoubles("/contacts/walls/point"), c.wallPoint);
        EXPECT_FALSE(Hdf5File::openReadOnly(dir / "snapshots/000000.h5").exists("/contacts"));
    }
    const std::string xml = readText(dir / "snapshots.xdmf");
    expectWellFormed(xml);
    EXPECT_EQ(countOf(xml, "TopologyType=\"Polyline\" NumberOfElements=\"2\""), 1u);
    EXPECT_EQ(countOf(xml, "<Grid Name=\"wall_contacts\""), 1u);
    EXPECT_EQ(countOf(xml,
                      "<Attribute Name=\"normal_force\" AttributeType=\"Scalar\" "
                      "Center=\"Cell\">"),
              1u);
    expectDataItemsExist(dir.path(), xml);
    // A restart from a checkpoint at that snapshot keeps it, contacts drawn as before.
    SnapshotWriter::resume(dir.path(), 0.25, 50, testWalls(), {"steel", "glass"});
    EXPECT_EQ(readText(dir / "snapshots.xdmf"), xml);
}

TEST(SnapshotWriter, ResumeBeforeEverySnapshotAndOnAnEmptyDirectory) {
    TempDir dir;
    {
        SnapshotWriter fresh = SnapshotWriter::resume(dir.path(), 1.0, 10, testWalls(), {});
        EXPECT_EQ(fresh.count(), 0u);
        writeThreeFrames(fresh);
    }
    // A checkpoint older than every snapshot (step criterion alone decides here).
    SnapshotWriter out = SnapshotWriter::resume(dir.path(), 10.0, 0, testWalls(), {});
    EXPECT_EQ(out.count(), 1u);
    EXPECT_TRUE(fs::exists(dir / "snapshots/000000.h5"));
    EXPECT_FALSE(fs::exists(dir / "snapshots/000001.h5"));
    EXPECT_FALSE(fs::exists(dir / "snapshots/000002.h5"));
    out.write(makeFrame(0.1, 1, 1));
    EXPECT_TRUE(fs::exists(dir / "snapshots/000001.h5"));
}

TEST(SnapshotWriter, ANewSeriesReplacesTheOldOneAndStaleTemporaries) {
    TempDir dir;
    {
        SnapshotWriter out(dir.path(), testWalls(), {});
        writeThreeFrames(out);
    }
    // What a killed writer leaves behind, and a file that is not ours.
    std::ofstream(dir / "snapshots/.000003.h5.tmp-AbC123") << "partial";
    std::ofstream(dir / ".snapshots.xdmf.tmp-XyZ789") << "partial";
    std::ofstream(dir / "notes.txt") << "keep me";
    SnapshotWriter out(dir.path(), {}, {});
    EXPECT_EQ(out.count(), 0u);
    EXPECT_FALSE(fs::exists(dir / "snapshots/000000.h5"));
    EXPECT_TRUE(fs::exists(dir / "notes.txt"));
    expectNoTemporaries(dir.path());
    out.write(makeFrame(0, 0, 4));
    const std::string xml = readText(dir / "snapshots.xdmf");
    EXPECT_EQ(countOf(xml, "TopologyType=\"Triangle\""), 0u);
    expectDataItemsExist(dir.path(), xml);
    EXPECT_TRUE(Hdf5File::openReadOnly(dir / "walls.h5").children("/").empty());
}

TEST(SnapshotWriter, ResumeRefusesAChangedWallSurface) {
    TempDir dir;
    {
        SnapshotWriter out(dir.path(), testWalls(), {});
        writeThreeFrames(out);
    }
    NamedWallSurfaces changed = testWalls();
    changed[1].second = extractWallSurface(*SphereCase().grid());
    const std::string msg =
        inputErrorOf([&] { SnapshotWriter::resume(dir.path(), 1.0, 200, changed, {}); });
    EXPECT_NE(msg.find("punch"), std::string::npos) << msg;
    EXPECT_NE(msg.find("000000.h5"), std::string::npos) << msg;
}

TEST(SnapshotWriter, RefusesWallNamesThatCannotNameGroups) {
    TempDir dir;
    for (const char* bad : {"", "a/b", ".", ".."}) {
        EXPECT_THROW(SnapshotWriter(dir.path(), {{bad, WallSurface{}}}, {}), UsageError) << bad;
    }
    EXPECT_THROW(SnapshotWriter(dir.path(), {{"die", WallSurface{}}, {"die", WallSurface{}}}, {}),
                 UsageError);
    EXPECT_THROW(SnapshotWriter(dir / "missing", {}, {}), UsageError);
}

TEST(SnapshotWriter, EmptySurfaceIsLeftOutOfTheXdmf) {
    TempDir dir;
    SnapshotWriter out(dir.path(), {{"empty", WallSurface{}}}, {});
    SnapshotFrame f = makeFrame(0, 0, 1);
    f.walls = {{"empty", translation(1, 2, 3)}};
    out.write(f);
    const std::string xml = readText(dir / "snapshots.xdmf");
    EXPECT_EQ(countOf(xml, "TopologyType=\"Triangle\""), 0u);
    expectDataItemsExist(dir.path(), xml);
}

// Auto compresses the wall vertices and the snapshots of more than kAutoCompressRows
// particles, and leaves smaller ones as they were; On compresses everything; Off nothing.
// What is read back does not depend on it.
TEST(SnapshotWriter, CompressionFollowsTheModeAndTheParticleCount) {
    TempDir dir;
    const auto datasetOf = [&](const char* sub, std::size_t number, const char* dataset) {
        return storageOf(SnapshotWriter::snapshotPath(dir / sub, number), dataset);
    };
    NamedWallSurfaces walls = testWalls();
    walls.emplace_back("ball", extractWallSurface(*SphereCase().grid()));
    ASSERT_GT(walls.back().second.vertexCount(), 1000u);
    SnapshotFrame small = makeFrame(0.0, 0, 3);
    small.walls = {{"ball", translation(0, 0, 0.01)}};
    const SnapshotFrame big = makeFrame(1.0, 10, kAutoCompressRows + 1);
    const SnapshotFrame limit = makeFrame(2.0, 20, kAutoCompressRows);
    for (const char* sub : {"auto", "on", "off"}) {
        fs::create_directories(dir / sub);
        const SnapshotCompression mode = std::string(sub) == "auto" ? SnapshotCompression::Auto
                                         : std::string(sub) == "on" ? SnapshotCompression::On
                                                                    : SnapshotCompression::Off;
        SnapshotWriter out(dir / sub, walls, {"steel", "glass"}, {}, mode);
        for (const SnapshotFrame* f : {&std::as_const(small), &big, &limit}) out.write(*f);
    }
    for (const char* dataset : {"/position", "/velocity", "/radius", "/id", "/connectivity"}) {
        EXPECT_FALSE(datasetOf("auto", 0, dataset).chunked) << dataset;
        EXPECT_TRUE(datasetOf("auto", 1, dataset).chunked) << dataset;
        EXPECT_FALSE(datasetOf("auto", 2, dataset).chunked) << dataset;
        EXPECT_TRUE(datasetOf("on", 0, dataset).chunked) << dataset;
        EXPECT_FALSE(datasetOf("off", 1, dataset).chunked) << dataset;
    }
    // Wall surfaces: the ball's thousands of vertices are compressed under Auto, in walls.h5
    // and where it moves in the snapshots; the planes' squares only under On.
    EXPECT_TRUE(storageOf(dir / "on/walls.h5", "/die/vertices").chunked);
    EXPECT_FALSE(storageOf(dir / "auto/walls.h5", "/die/vertices").chunked);
    EXPECT_TRUE(storageOf(dir / "auto/walls.h5", "/ball/vertices").chunked);
    EXPECT_FALSE(storageOf(dir / "off/walls.h5", "/ball/vertices").chunked);
    EXPECT_TRUE(datasetOf("auto", 0, "/walls/ball/vertices").chunked);
    EXPECT_FALSE(datasetOf("auto", 0, "/walls/ball/pose").chunked);
    EXPECT_FALSE(datasetOf("off", 0, "/walls/ball/vertices").chunked);
    EXPECT_LT(fs::file_size(SnapshotWriter::snapshotPath(dir / "auto", 1)),
              fs::file_size(SnapshotWriter::snapshotPath(dir / "off", 1)) / 2);
    const Hdf5File on = Hdf5File::openReadOnly(SnapshotWriter::snapshotPath(dir / "on", 1));
    const Hdf5File off = Hdf5File::openReadOnly(SnapshotWriter::snapshotPath(dir / "off", 1));
    for (const char* dataset : {"/position", "/velocity", "/speed", "/radius"}) {
        EXPECT_EQ(on.readDoubles(dataset), off.readDoubles(dataset)) << dataset;
    }
    EXPECT_EQ(on.readUInt64s("/id"), big.id);
    EXPECT_EQ(on.readUInt32s("/material"), big.material);
}

}  // namespace
}  // namespace sdfdem
