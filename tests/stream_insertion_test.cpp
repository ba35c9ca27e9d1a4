// Pouring by rate (solver/engine/stream_insertion.h): the amount each batch tops up to, the
// end by total mass, by stop time and by a region that stays full, the default batch interval
// against the kinematics it is derived from, and batches that depend only on the state.
#include "solver/engine/stream_insertion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"

namespace sdfdem {
namespace {

constexpr double kDensity = 2500.0;

/// A stream of 1 mm spheres into the box [0, 10 mm]³ from t = 0.
InsertionSpec streamInCube() {
    InsertionSpec in;
    in.where = "stream_test";
    in.pattern = InsertionSpec::Pattern::Stream;
    in.diameter.value = 1e-3;
    in.regionMin = {0.0, 0.0, 0.0};
    in.regionMax = {0.01, 0.01, 0.01};
    return in;
}

double sphereMass() {
    return kDensity * M_PI / 6.0 * 1e-9;
}

/// Places batches until the stream ends (at most `most`), each into an empty region when
/// `leaves` (the powder has fallen out), else among everything placed so far.
std::vector<std::vector<NewParticle>> pour(const InsertionSpec& in, double interval,
                                           StreamState& st, bool leaves, int most,
                                           std::vector<std::string>* warnings = nullptr) {
    std::vector<Vec3> positions;
    std::vector<double> radii;
    InsertionObstacles obstacles;
    obstacles.positions = &positions;
    obstacles.radii = &radii;
    std::vector<std::vector<NewParticle>> batches;
    for (int b = 0; b < most && !st.done; ++b) {
        batches.push_back(placeStreamBatch(in, interval, 7, 0, kDensity, obstacles, st,
                                           [&](const std::string& w) {
                                               if (warnings) warnings->push_back(w);
                                           }));
        if (leaves) positions.clear(), radii.clear();
        for (const NewParticle& p : batches.back()) {
            if (leaves) continue;
            positions.push_back(p.position);
            radii.push_back(p.radius);
        }
    }
    return batches;
}

// Each batch tops the poured mass up to rate · (b + 1) · interval: at least that, and short of
// it by less than one sphere. The stream ends at its total mass, past it by less than a sphere.
TEST(StreamInsertion, EachBatchTopsTheMassUpToWhatTheRateAskedFor) {
    InsertionSpec in = streamInCube();
    in.massRate = 0.002;  // kg/s
    in.totalMass = 2e-4;  // kg: 153 spheres of 1.309 mg
    const double interval = 0.01;
    StreamState st;
    std::vector<Vec3> none;
    std::vector<double> noRadii;
    InsertionObstacles empty;
    empty.positions = &none;
    empty.radii = &noRadii;
    for (std::uint64_t b = 0; !st.done; ++b) {
        ASSERT_LT(b, 100u);
        placeStreamBatch(in, interval, 7, 0, kDensity, empty, st, {});
        const double asked =
            std::min(in.massRate * static_cast<double>(b + 1) * interval, in.totalMass);
        EXPECT_GE(st.mass, asked - 1e-18) << "batch " << b;
        EXPECT_LT(st.mass, asked + sphereMass()) << "batch " << b;
        EXPECT_NEAR(st.mass, static_cast<double>(st.particles) * sphereMass(), 1e-15);
    }
    EXPECT_EQ(st.batches, 10u);  // 0.002 kg/s reaches 2e-4 kg after 0.1 s
    EXPECT_GE(st.mass, in.totalMass);
}

// A particle rate delivers floor(rate · t) particles by each batch; a stop time ends the stream
// at the last batch before it, with what the rate asked for by the stop.
TEST(StreamInsertion, AParticleRateEndsAtItsStopWithRateTimesDuration) {
    InsertionSpec in = streamInCube();
    in.particleRate = 1234.0;  // 1/s
    in.time = 0.05;
    in.stop = 0.125;
    const double interval = 0.01;
    StreamState st;
    const auto batches = pour(in, interval, st, /*leaves=*/true, 100);
    ASSERT_TRUE(st.done);
    EXPECT_EQ(st.batches, 8u);          // batches at 0.05, 0.06, …, 0.12
    EXPECT_EQ(batches[0].size(), 12u);  // floor(1234 · 0.01)
    EXPECT_EQ(st.particles, static_cast<std::uint64_t>(std::floor(1234.0 * 0.075)));  // 92
    EXPECT_DOUBLE_EQ(streamBatchTime(in, interval, 7), 0.05 + 7 * 0.01);
}

// Nothing leaves the region: it fills (random placement jams near a fraction of 0.3), the
// stream waits for room for kStreamMaxIdleBatches batches, then ends with a warning saying
// how much it poured. No two spheres overlap.
TEST(StreamInsertion, ARegionThatStaysFullEndsTheStreamWithAWarning) {
    InsertionSpec in = streamInCube();
    in.massRate = 1.0;  // far more than fits
    in.totalMass = 1.0;
    StreamState st;
    std::vector<std::string> warnings;
    const auto batches = pour(in, 0.01, st, /*leaves=*/false, 1000, &warnings);
    ASSERT_TRUE(st.done);
    EXPECT_EQ(st.idle, kStreamMaxIdleBatches);
    std::vector<NewParticle> all;
    for (const auto& b : batches) all.insert(all.end(), b.begin(), b.end());
    EXPECT_EQ(all.size(), st.particles);
    const double fraction = static_cast<double>(all.size()) * M_PI / 6.0 * 1e-9 / 1e-6;
    EXPECT_GT(fraction, 0.2);
    EXPECT_LT(fraction, 0.4);
    for (std::size_t i = 0; i < all.size(); ++i)
        for (std::size_t j = i + 1; j < all.size(); ++j)
            ASSERT_GE((all[i].position - all[j].position).norm(), 1e-3 * (1 - 1e-12))
                << i << " " << j;
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find(std::to_string(st.particles) + " particles"), std::string::npos)
        << warnings[0];
    EXPECT_NE(warnings[0].find("of total_mass = 1 kg"), std::string::npos) << warnings[0];
}

// A batch depends on the stream's state and the obstacles only: from a copy of the state the
// next batches are the same, as after a restart from a checkpoint.
TEST(StreamInsertion, BatchesFromACopiedStateAreTheSame) {
    InsertionSpec in = streamInCube();
    in.massRate = 0.01;
    in.stop = 1.0;
    StreamState st;
    pour(in, 0.01, st, true, 5);
    StreamState copy = st;
    const auto a = pour(in, 0.01, st, true, 3);
    const auto b = pour(in, 0.01, copy, true, 3);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        ASSERT_EQ(a[k].size(), b[k].size());
        for (std::size_t i = 0; i < a[k].size(); ++i) EXPECT_EQ(a[k][i].position, b[k][i].position);
    }
    EXPECT_EQ(st.mass, copy.mass);
}

// The default interval is the time to fall through the region: h = v₀ t + ½ g t².
TEST(StreamInsertion, TheDefaultIntervalIsTheFallTimeThroughTheRegion) {
    InsertionSpec in = streamInCube();
    in.regionMax = {0.01, 0.01, 0.02};  // 20 mm tall
    const Vec3 g(0, 0, -9.81);
    EXPECT_NEAR(streamBatchInterval(in, g), std::sqrt(2 * 0.02 / 9.81), 1e-15);
    in.velocity = {0.0, 0.0, -0.3};
    const double t = streamBatchInterval(in, g);
    EXPECT_NEAR(0.3 * t + 0.5 * 9.81 * t * t, 0.02, 1e-15);
    in.batchInterval = 0.004;
    EXPECT_EQ(streamBatchInterval(in, g), 0.004);
    in.batchInterval = 0.0;
    in.velocity = {0.0, 0.0, 0.0};
    EXPECT_THROW(streamBatchInterval(in, Vec3::Zero()), UsageError);
    in.velocity = {0.0, 0.5, 0.0};  // no gravity: out sideways through the 10 mm width
    EXPECT_NEAR(streamBatchInterval(in, Vec3::Zero()), 0.01 / 0.5, 1e-15);
}

}  // namespace
}  // namespace sdfdem
