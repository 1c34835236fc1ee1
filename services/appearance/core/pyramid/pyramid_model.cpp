#include "services/appearance/core/pyramid/pyramid_model.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "services/appearance/core/pyramid/pyramid_model.pb.h"

namespace farsight::appearance::pyramid {

namespace {

namespace pb = farsight::appearance::pyramid::proto;

void toTensor(const float* data, std::initializer_list<std::uint32_t> shape, pb::Tensor& t) {
  t.Clear();
  std::size_t n = 1;
  for (auto s : shape) {
    t.add_shape(s);
    n *= s;
  }
  t.mutable_values()->Add(data, data + n);
}

// Reads a tensor of exactly `shape` into dst (resized by the caller).
Status fromTensor(const pb::Tensor& t, std::initializer_list<std::uint32_t> shape, float* dst, const std::string& name) {
  if (static_cast<std::size_t>(t.shape_size()) != shape.size()) return makeError(name + ": wrong rank");
  std::size_t n = 1;
  int i = 0;
  for (auto s : shape) {
    if (t.shape(i++) != s) return makeError(name + ": wrong shape");
    n *= s;
  }
  if (static_cast<std::size_t>(t.values_size()) != n) return makeError(name + ": value count differs from its shape");
  for (std::size_t k = 0; k < n; ++k) {
    const float v = t.values(static_cast<int>(k));
    if (!std::isfinite(v)) return makeError(name + ": not finite");
    dst[k] = v;
  }
  return okStatus();
}

}  // namespace

std::string defaultPyramidModelPath() { return FARSIGHT_DEFAULT_PYRAMID_MODEL; }

Status PyramidModel::validate() const {
  if (Status s = pyramid.validate(); !s) return s;
  if (cnn) {
    if (Status s = cnn->validate(); !s) return s;
  }
  if (rbf) {
    const int dim = rbf->window_rows * rbf->window_cols * 3;
    if (rbf->window_rows < 1 || rbf->window_cols < 1 || rbf->centres.cols() != dim || rbf->centres.rows() < 1) {
      return makeError("rbf.centres: wrong shape");
    }
    if (static_cast<Eigen::Index>(rbf->betas.size()) != rbf->centres.rows()) return makeError("rbf.betas: one per centre");
    if (rbf->default_weights.size() != rbf->centres.rows() + 1) return makeError("rbf.default_weights: wrong size");
    if (!rbf->centres.allFinite() || !rbf->default_weights.allFinite()) return makeError("rbf: not finite");
    for (float b : rbf->betas) {
      if (!(b > 0.0f) || !std::isfinite(b)) return makeError("rbf.betas: must be finite and > 0");
    }
  }
  return okStatus();
}

Status checkModelGeometry(const PyramidConfig& model, const PyramidConfig& learner) {
  if (model.band_rows != learner.band_rows) return makeError("pyramid.band_rows: differs from the model's");
  if (std::abs(model.band_height_m - learner.band_height_m) > 1e-6) {
    return makeError("pyramid.band_height_m: differs from the model's");
  }
  if (model.footline_row != learner.footline_row) return makeError("pyramid.footline_row: differs from the model's");
  if (std::abs(model.detail_distance_m - learner.detail_distance_m) > 1e-6) {
    return makeError("pyramid.detail_distance_m: differs from the model's");
  }
  if (std::abs(model.ground_mean_target - learner.ground_mean_target) > 1e-6) {
    return makeError("pyramid.ground_mean_target: differs from the model's");
  }
  return okStatus();
}

Status savePyramidModel(const PyramidModel& model, const std::string& path) {
  if (Status s = model.validate(); !s) return makeError(path + ": " + s.error().message);
  pb::PyramidModel m;
  m.set_format_version(kPyramidModelFormatVersion);
  auto* g = m.mutable_pyramid();
  g->set_min_distance_m(model.pyramid.min_distance_m);
  g->set_scale_count(static_cast<std::uint32_t>(model.pyramid.scale_count));
  g->set_scale_ratio(model.pyramid.scale_ratio);
  g->set_band_rows(static_cast<std::uint32_t>(model.pyramid.band_rows));
  g->set_band_height_m(model.pyramid.band_height_m);
  g->set_footline_row(static_cast<std::uint32_t>(model.pyramid.footline_row));
  g->set_detail_distance_m(model.pyramid.detail_distance_m);
  g->set_ground_mean_target(model.pyramid.ground_mean_target);
  m.set_description(model.description);
  if (model.cnn) {
    const CnnWeights& w = *model.cnn;
    const auto u = [](int v) { return static_cast<std::uint32_t>(v); };
    auto* c = m.mutable_cnn();
    c->set_input_rows(u(w.arch.input_rows));
    c->set_input_cols(u(w.arch.input_cols));
    c->set_c0_maps(u(w.arch.c0_maps));
    c->set_c0_kernel(u(w.arch.c0_kernel));
    c->set_s0_pool(u(w.arch.s0_pool));
    c->set_c1_maps(u(w.arch.c1_maps));
    c->set_c1_kernel(u(w.arch.c1_kernel));
    toTensor(w.c0_weights.data(), {u(static_cast<int>(w.c0_weights.rows())), u(static_cast<int>(w.c0_weights.cols()))},
             *c->mutable_c0_weights());
    toTensor(w.c0_bias.data(), {u(static_cast<int>(w.c0_bias.size()))}, *c->mutable_c0_bias());
    toTensor(w.c1_weights.data(), {u(static_cast<int>(w.c1_weights.rows())), u(static_cast<int>(w.c1_weights.cols()))},
             *c->mutable_c1_weights());
    toTensor(w.c1_bias.data(), {u(static_cast<int>(w.c1_bias.size()))}, *c->mutable_c1_bias());
    toTensor(w.output_weights.data(), {u(static_cast<int>(w.output_weights.size()))}, *c->mutable_output_weights());
  }
  if (model.rbf) {
    const RbfModel& r = *model.rbf;
    auto* p = m.mutable_rbf();
    p->set_window_rows(static_cast<std::uint32_t>(r.window_rows));
    p->set_window_cols(static_cast<std::uint32_t>(r.window_cols));
    toTensor(r.centres.data(), {static_cast<std::uint32_t>(r.centres.rows()), static_cast<std::uint32_t>(r.centres.cols())},
             *p->mutable_centres());
    toTensor(r.betas.data(), {static_cast<std::uint32_t>(r.betas.size())}, *p->mutable_betas());
    toTensor(r.default_weights.data(), {static_cast<std::uint32_t>(r.default_weights.size())},
             *p->mutable_default_weights());
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return makeError(path + ": cannot open for writing");
  if (!m.SerializeToOstream(&out)) return makeError(path + ": write failed");
  out.close();
  if (!out) return makeError(path + ": write failed");
  return okStatus();
}

Result<PyramidModel> loadPyramidModel(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(path + ": cannot open");
  pb::PyramidModel m;
  if (!m.ParseFromIstream(&in)) return makeError(path + ": not a pyramid model file (protobuf parse failed)");
  if (m.format_version() != kPyramidModelFormatVersion) {
    return makeError(path + ": format_version " + std::to_string(m.format_version()) + ", expected " +
                     std::to_string(kPyramidModelFormatVersion));
  }
  PyramidModel model;
  const auto& g = m.pyramid();
  model.pyramid.min_distance_m = g.min_distance_m();
  model.pyramid.scale_count = static_cast<int>(g.scale_count());
  model.pyramid.scale_ratio = g.scale_ratio();
  model.pyramid.band_rows = static_cast<int>(g.band_rows());
  model.pyramid.band_height_m = g.band_height_m();
  model.pyramid.footline_row = static_cast<int>(g.footline_row());
  model.pyramid.detail_distance_m = g.detail_distance_m();
  model.pyramid.ground_mean_target = g.ground_mean_target();
  model.description = m.description();
  const auto fail = [&path](const Status& s) { return makeError(path + ": " + s.error().message); };
  if (m.has_cnn()) {
    const auto& c = m.cnn();
    CnnWeights w;
    w.arch.input_rows = static_cast<int>(c.input_rows());
    w.arch.input_cols = static_cast<int>(c.input_cols());
    w.arch.c0_maps = static_cast<int>(c.c0_maps());
    w.arch.c0_kernel = static_cast<int>(c.c0_kernel());
    w.arch.s0_pool = static_cast<int>(c.s0_pool());
    w.arch.c1_maps = static_cast<int>(c.c1_maps());
    w.arch.c1_kernel = static_cast<int>(c.c1_kernel());
    if (Status s = w.arch.validate(); !s) return fail(s);
    const auto u = [](int v) { return static_cast<std::uint32_t>(v); };
    const int k = w.arch.c0_kernel, k1 = w.arch.c1_kernel;
    w.c0_weights.resize(w.arch.c0_maps, 3 * k * k);
    w.c0_bias.resize(w.arch.c0_maps);
    w.c1_weights.resize(w.arch.c1_maps, w.arch.c0_maps * k1 * k1);
    w.c1_bias.resize(w.arch.c1_maps);
    w.output_weights.resize(w.arch.featureDim() + 1);
    for (Status s : {fromTensor(c.c0_weights(), {u(w.arch.c0_maps), u(3 * k * k)}, w.c0_weights.data(), "cnn.c0_weights"),
                     fromTensor(c.c0_bias(), {u(w.arch.c0_maps)}, w.c0_bias.data(), "cnn.c0_bias"),
                     fromTensor(c.c1_weights(), {u(w.arch.c1_maps), u(w.arch.c0_maps * k1 * k1)}, w.c1_weights.data(),
                                "cnn.c1_weights"),
                     fromTensor(c.c1_bias(), {u(w.arch.c1_maps)}, w.c1_bias.data(), "cnn.c1_bias"),
                     fromTensor(c.output_weights(), {u(w.arch.featureDim() + 1)}, w.output_weights.data(),
                                "cnn.output_weights")}) {
      if (!s) return fail(s);
    }
    model.cnn = std::move(w);
  }
  if (m.has_rbf()) {
    const auto& p = m.rbf();
    RbfModel r;
    r.window_rows = static_cast<int>(p.window_rows());
    r.window_cols = static_cast<int>(p.window_cols());
    if (r.window_rows < 1 || r.window_cols < 1 || r.window_rows > 64 || r.window_cols > 64) {
      return makeError(path + ": rbf window size out of range");
    }
    if (p.centres().shape_size() != 2) return makeError(path + ": rbf.centres: wrong rank");
    const std::uint32_t n = p.centres().shape(0);
    const auto dim = static_cast<std::uint32_t>(r.window_rows * r.window_cols * 3);
    if (n < 1 || n > 4096) return makeError(path + ": rbf.centres: count out of range");
    r.centres.resize(n, dim);
    r.betas.resize(n);
    r.default_weights.resize(n + 1);
    for (Status s : {fromTensor(p.centres(), {n, dim}, r.centres.data(), "rbf.centres"),
                     fromTensor(p.betas(), {n}, r.betas.data(), "rbf.betas"),
                     fromTensor(p.default_weights(), {n + 1}, r.default_weights.data(), "rbf.default_weights")}) {
      if (!s) return fail(s);
    }
    model.rbf = std::move(r);
  }
  if (Status s = model.validate(); !s) return fail(s);
  return model;
}

}  // namespace farsight::appearance::pyramid
