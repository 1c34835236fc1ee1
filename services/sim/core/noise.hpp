#pragma once
// Deterministic hashing and precomputed value-noise tables for the simulator.
// Everything here is a pure function of its seed, so the same seed gives
// byte-identical worlds and images on the same binary. Thread safe (const).

#include <cmath>
#include <cstdint>
#include <vector>

namespace farsight::sim {

// SplitMix64 finaliser: a cheap, well-mixed 64-bit hash.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

inline std::uint64_t hashCombine(std::uint64_t a, std::uint64_t b) { return mix64(a ^ (mix64(b) + 0x632be59bd9b4e019ULL)); }

// Uniform in [0, 1) from a hash value.
inline double hashToUnit(std::uint64_t h) { return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0); }

// Counter-based generator: stateless draws keyed by (seed, counter), so sensor
// noise does not depend on the order in which pixels are rendered.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(mix64(seed)) {}
  std::uint64_t next() { return mix64(state_++); }
  double uniform() { return hashToUnit(next()); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal by Box-Muller (one of the pair is dropped for simplicity).
  double normal();

 private:
  std::uint64_t state_;
};

// A tileable 2-D value-noise table (smooth, feature size kFeatureTexels) that
// is sampled bilinearly: fBm textures then cost a few table reads per pixel.
class NoiseTable {
 public:
  static constexpr int kSize = 512;
  static constexpr int kFeatureTexels = 8;

  explicit NoiseTable(std::uint64_t seed);

  // Smooth noise in [0, 1] at (u, v) measured in noise features (one unit =
  // one lattice cell); wraps every kSize / kFeatureTexels units.
  float sample(double u, double v) const {
    const double x = u * kFeatureTexels;
    const double y = v * kFeatureTexels;
    const double xf = std::floor(x);
    const double yf = std::floor(y);
    const float tx = static_cast<float>(x - xf);
    const float ty = static_cast<float>(y - yf);
    // kSize is a power of two, so masking wraps negative coordinates too.
    const int x0 = static_cast<int>(static_cast<long long>(xf) & (kSize - 1));
    const int y0 = static_cast<int>(static_cast<long long>(yf) & (kSize - 1));
    const int x1 = (x0 + 1) & (kSize - 1);
    const int y1 = (y0 + 1) & (kSize - 1);
    const float* r0 = &table_[static_cast<std::size_t>(y0 * kSize)];
    const float* r1 = &table_[static_cast<std::size_t>(y1 * kSize)];
    const float a = r0[x0] + (r0[x1] - r0[x0]) * tx;
    const float b = r1[x0] + (r1[x1] - r1[x0]) * tx;
    return a + (b - a) * ty;
  }

  // Fractal sum of `octaves` octaves (gain 0.5, lacunarity ~2.03, rotated per
  // octave to hide the lattice), normalised to about [0, 1].
  float fbm(double u, double v, int octaves) const;

 private:
  std::vector<float> table_;
};

}  // namespace farsight::sim
