// Checkpoints (solver/run/checkpoint.h): a state written and read back is the same state, and a
// checkpoint whose arrays disagree in length is refused before any of them is indexed.
#include "solver/run/checkpoint.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"
#include "solver/output/hdf5_file.h"
#include "test_meshes.h"

namespace sdfdem {
namespace {

Checkpoint threeParticles() {
    Checkpoint c;
    SimulationState& s = c.state;
    s.time = 0.125;
    s.step = 125000;
    s.nextId = 3;
    for (std::uint64_t k = 0; k < 3; ++k) {
        const double x = 1e-3 * static_cast<double>(k);
        s.particles.add(k, Vec3(x, 0, 0), Vec3(0, 0, -x), Vec3(x, x, 0), 5e-4, 2500.0, 0);
        s.referencePositions.push_back(Vec3(x, 1e-6, 0));
    }
    s.particles.force.assign(3, Vec3(0, 0, -1e-5));
    s.particles.torque.assign(3, Vec3(1e-9, 0, 0));
    s.pairHistory = {{0, 1, Vec3(1e-7, 0, 0)}, {1, 2, Vec3(0, 2e-7, 0)}};
    s.wallHistory = {{2, 0, Vec3(0, 0, 3e-7)}};
    s.insertionDone = {1, 0};
    s.streams = {StreamState{}, StreamState{12, 3456, 4.5e-3, 2, false}};
    s.lost = {{7, 0.05, Vec3(0.1, 0, 0)}};
    c.endTime = 0.5;
    c.scenarioFile = "/somewhere/drop.toml";
    c.scenarioText = "[simulation]\nname = \"drop\"\n";
    c.build = BuildRecord{true, "0.1.0", "0123456789ab", "AVX2"};
    return c;
}

TEST(Checkpoint, ReadsBackWhatWasWritten) {
    const auto dir = test::freshDirectory("checkpoint_round_trip");
    const Checkpoint c = threeParticles();
    writeCheckpoint(dir / "checkpoint.h5", c);
    const Checkpoint r = readCheckpoint(dir / "checkpoint.h5");
    EXPECT_EQ(r.state.time, c.state.time);
    EXPECT_TRUE(r.build.recorded);
    EXPECT_EQ(r.build.version, "0.1.0");
    EXPECT_EQ(r.build.commit, "0123456789ab");
    EXPECT_EQ(r.build.simd, "AVX2");
    EXPECT_EQ(r.state.step, c.state.step);
    EXPECT_EQ(r.state.particles.position, c.state.particles.position);
    EXPECT_EQ(r.state.particles.angularVelocity, c.state.particles.angularVelocity);
    EXPECT_EQ(r.state.particles.invInertia, c.state.particles.invInertia);
    EXPECT_EQ(r.state.referencePositions, c.state.referencePositions);
    ASSERT_EQ(r.state.pairHistory.size(), 2u);
    EXPECT_EQ(r.state.pairHistory[1].idHigh, 2u);
    EXPECT_EQ(r.state.pairHistory[1].spring, c.state.pairHistory[1].spring);
    ASSERT_EQ(r.state.wallHistory.size(), 1u);
    EXPECT_EQ(r.state.wallHistory[0].spring, c.state.wallHistory[0].spring);
    ASSERT_EQ(r.state.lost.size(), 1u);
    EXPECT_EQ(r.state.lost[0].time, 0.05);
    EXPECT_EQ(r.scenarioText, c.scenarioText);
    ASSERT_EQ(r.state.streams.size(), 2u);  // a stream's progress, for a restart mid-pour
    EXPECT_EQ(r.state.streams[1].batches, 12u);
    EXPECT_EQ(r.state.streams[1].particles, 3456u);
    EXPECT_EQ(r.state.streams[1].mass, 4.5e-3);
    EXPECT_EQ(r.state.streams[1].idle, 2u);
    EXPECT_FALSE(r.state.streams[1].done);
}

// Each dataset replaced by one of another length: the message names the dataset. Before the
// lengths were checked, a short id_high or lost/time was read past its end, a short spring
// array threw std::out_of_range (an "internal error", exit 3) and a short reference_position
// went unnoticed into the neighbour lists.
TEST(Checkpoint, ArraysOfDifferentLengthsAreRefusedNamingTheDataset) {
    const auto dir = test::freshDirectory("checkpoint_lengths");
    const std::vector<std::uint64_t> one = {0};
    const std::vector<double> oneVec3 = {0, 0, 0}, oneDouble = {0};
    const std::vector<std::pair<std::string, std::function<void(Hdf5File&, const std::string&)>>>
        damages = {
            {"/history/pairs/id_high",
             [&](Hdf5File& f, const std::string& d) { f.writeUInt64s(d, one.data(), {1}); }},
            {"/history/pairs/spring",
             [&](Hdf5File& f, const std::string& d) {
                 f.writeDoubles(d, oneVec3.data(), {1, 3});
             }},
            {"/history/walls/spring",
             [&](Hdf5File& f, const std::string& d) {
                 f.writeDoubles(d, nullptr, {0, 3});
             }},
            {"/lost/time",
             [&](Hdf5File& f, const std::string& d) { f.writeDoubles(d, nullptr, {0}); }},
            {"/particles/reference_position",
             [&](Hdf5File& f, const std::string& d) {
                 f.writeDoubles(d, oneVec3.data(), {1, 3});
             }},
            {"/particles/mass",
             [&](Hdf5File& f, const std::string& d) { f.writeDoubles(d, oneDouble.data(), {1}); }},
            {"/insertions/stream_mass",
             [&](Hdf5File& f, const std::string& d) { f.writeDoubles(d, oneDouble.data(), {1}); }},
            {"/scenario/text",
             [&](Hdf5File& f, const std::string& d) {
                 f.writeStrings(d, {"a", "b"});
             }},
        };
    for (const auto& [dataset, damage] : damages) {
        const auto path = dir / "checkpoint.h5";
        writeCheckpoint(path, threeParticles());
        {
            Hdf5File f = Hdf5File::openReadWrite(path);
            damage(f, dataset);
            f.close();
        }
        try {
            readCheckpoint(path);
            ADD_FAILURE() << dataset << ": the damaged checkpoint was read";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(dataset), std::string::npos) << e.what();
        }
    }
}

TEST(Checkpoint, AnUnrecordedBuildReadsBackAsUnrecorded) {
    const auto dir = test::freshDirectory("checkpoint_no_build");
    Checkpoint c = threeParticles();
    c.build = BuildRecord{};
    writeCheckpoint(dir / "checkpoint.h5", c);
    EXPECT_FALSE(readCheckpoint(dir / "checkpoint.h5").build.recorded);
}

// The restart rule: the same commit continues, another commit is refused, and what cannot be
// checked continues with a warning that says so.
TEST(Checkpoint, ARestartContinuesOnlyTheSameSources) {
    const BuildRecord running{true, "0.1.0", "0123456789ab", "AVX2"};
    const std::filesystem::path file = "out/run/checkpoint.h5";
    EXPECT_EQ(checkpointBuildNote(running, running, file), "");

    BuildRecord other = running;
    other.commit = "ba9876543210";
    try {
        checkpointBuildNote(other, running, file);
        FAIL() << "a checkpoint of another commit was accepted";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("out/run/checkpoint.h5"), std::string::npos) << what;
        EXPECT_NE(what.find("ba9876543210"), std::string::npos) << what;
        EXPECT_NE(what.find("0123456789ab"), std::string::npos) << what;
        EXPECT_NE(e.hint().find("ba9876543210"), std::string::npos) << e.hint();
    }

    BuildRecord sse2 = running;
    sse2.simd = "SSE2";
    const std::string simdNote = checkpointBuildNote(sse2, running, file);
    EXPECT_NE(simdNote.find("SSE2"), std::string::npos) << simdNote;
    EXPECT_NE(simdNote.find("continues"), std::string::npos) << simdNote;

    BuildRecord dirty = running;
    dirty.commit = "0123456789ab-dirty";
    EXPECT_NE(checkpointBuildNote(dirty, dirty, file).find("cannot be checked"), std::string::npos);
    EXPECT_NE(checkpointBuildNote(BuildRecord{}, running, file).find("does not say"),
              std::string::npos);
}

}  // namespace
}  // namespace sdfdem
