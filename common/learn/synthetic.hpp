#pragma once
// Seeded synthetic labelled sets with known structure, for tests, the
// benchmark and smoke runs of the training tools. Four classes named as
// H's cost classes (kCostClassNames). Deterministic in the seed.
#include <cstdint>

#include "common/learn/labelled_set.hpp"

namespace farsight::learn {

// Class c (0..3) on the circle of radius c + 1 in inputs "x", "y" (angle
// uniform, radius + N(0, radial_noise^2)), plus extra_inputs inputs
// "noise<i>" ~ N(0, 1) that carry no information. Not linearly separable.
LabelledSet makeRingsSet(int samples_per_class, int extra_inputs, double radial_noise, std::uint32_t seed);

// Class c (0..3) ~ N(separation * e_c, I) in `inputs` dimensions (inputs >=
// 4; e_c the c-th unit vector), inputs named "f<i>". Any two class means are
// separation * sqrt(2) apart, so the Bayes error between two classes is
// Phi(-separation / sqrt(2)); the optimal classifier is linear.
LabelledSet makeBlobsSet(int samples_per_class, int inputs, double separation, std::uint32_t seed);

}  // namespace farsight::learn
