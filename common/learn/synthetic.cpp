#include "common/learn/synthetic.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <string>

namespace farsight::learn {
namespace {

LabelledSet namedSet(std::string name, std::vector<std::string> features) {
  LabelledSet set;
  set.name = std::move(name);
  set.feature_names = std::move(features);
  set.class_names.assign(kCostClassNames.begin(), kCostClassNames.end());
  return set;
}

}  // namespace

LabelledSet makeRingsSet(int samples_per_class, int extra_inputs, double radial_noise, std::uint32_t seed) {
  std::vector<std::string> names{"x", "y"};
  for (int i = 0; i < extra_inputs; ++i) names.push_back("noise" + std::to_string(i));
  LabelledSet set = namedSet("rings_seed" + std::to_string(seed), names);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < samples_per_class; ++i) {
    for (int c = 0; c < 4; ++c) {
      const double a = angle(rng);
      const double r = (c + 1.0) + radial_noise * normal(rng);
      LabelledSample s;
      s.features = {r * std::cos(a), r * std::sin(a)};
      for (int e = 0; e < extra_inputs; ++e) s.features.push_back(normal(rng));
      s.label = c;
      s.source = "rings";
      set.samples.push_back(std::move(s));
    }
  }
  return set;
}

LabelledSet makeBlobsSet(int samples_per_class, int inputs, double separation, std::uint32_t seed) {
  std::vector<std::string> names;
  for (int i = 0; i < inputs; ++i) names.push_back("f" + std::to_string(i));
  LabelledSet set = namedSet("blobs_seed" + std::to_string(seed), names);
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < samples_per_class; ++i) {
    for (int c = 0; c < 4; ++c) {
      LabelledSample s;
      for (int d = 0; d < inputs; ++d) s.features.push_back(normal(rng) + (d == c ? separation : 0.0));
      s.label = c;
      s.source = "blobs";
      set.samples.push_back(std::move(s));
    }
  }
  return set;
}

}  // namespace farsight::learn
