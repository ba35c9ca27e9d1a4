// Random numbers whose sequence is the same on every platform and standard library: mt19937_64
// (fully specified by the standard) with our own uniform and normal draws, because
// std::uniform_real_distribution and std::normal_distribution are implementation-defined.
// Insertion uses it so that a seed gives the same packing everywhere; tests use it for noise.
//
// Example:
//   PortableRandom rng(42);
//   const double x = rng.uniform(-1.0, 1.0), z = rng.normal();
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace sdfdem {

class PortableRandom {
  public:
    explicit PortableRandom(std::uint64_t seed) : engine_(seed) {}
    /// Uniform in [0, 1) from the top 53 bits of one draw.
    double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
    /// Uniform in [a, b).
    double uniform(double a, double b) { return a + (b - a) * uniform(); }
    /// Standard normal by Box–Muller: √(−2 ln u₁) cos(2π u₂), u₁ ∈ (0, 1).
    double normal() {
        double u = uniform();
        while (u <= 0.0) u = uniform();
        return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * uniform());
    }

  private:
    std::mt19937_64 engine_;
};

}  // namespace sdfdem
