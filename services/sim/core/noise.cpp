#include "services/sim/core/noise.hpp"

#include <algorithm>
#include <cmath>

namespace farsight::sim {

double Rng::normal() {
  const double u1 = std::max(uniform(), 1e-300);
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

NoiseTable::NoiseTable(std::uint64_t seed) : table_(static_cast<std::size_t>(kSize) * kSize) {
  // Random lattice values, interpolated with the quintic fade so the table is
  // C2-smooth; bilinear reads of it are then visually smooth as well.
  constexpr int lattice = kSize / kFeatureTexels;
  std::vector<float> lat(static_cast<std::size_t>(lattice) * lattice);
  for (int i = 0; i < lattice * lattice; ++i) {
    lat[static_cast<std::size_t>(i)] = static_cast<float>(hashToUnit(hashCombine(seed, static_cast<std::uint64_t>(i))));
  }
  auto fade = [](double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); };
  for (int y = 0; y < kSize; ++y) {
    const int ly = y / kFeatureTexels;
    const double fy = fade(static_cast<double>(y % kFeatureTexels) / kFeatureTexels);
    for (int x = 0; x < kSize; ++x) {
      const int lx = x / kFeatureTexels;
      const double fx = fade(static_cast<double>(x % kFeatureTexels) / kFeatureTexels);
      auto at = [&](int ix, int iy) {
        return static_cast<double>(lat[static_cast<std::size_t>((iy % lattice) * lattice + (ix % lattice))]);
      };
      const double a = at(lx, ly) + (at(lx + 1, ly) - at(lx, ly)) * fx;
      const double b = at(lx, ly + 1) + (at(lx + 1, ly + 1) - at(lx, ly + 1)) * fx;
      table_[static_cast<std::size_t>(y * kSize + x)] = static_cast<float>(a + (b - a) * fy);
    }
  }
}

float NoiseTable::fbm(double u, double v, int octaves) const {
  float sum = 0.0F;
  float amp = 0.5F;
  float norm = 0.0F;
  for (int i = 0; i < octaves; ++i) {
    sum += amp * sample(u + 17.3 * i, v - 31.7 * i);
    norm += amp;
    // Rotate by ~37 degrees and scale by 2.03 per octave.
    const double nu = 1.62 * u - 1.22 * v;
    const double nv = 1.22 * u + 1.62 * v;
    u = nu;
    v = nv;
    amp *= 0.5F;
  }
  return sum / norm;
}

}  // namespace farsight::sim
