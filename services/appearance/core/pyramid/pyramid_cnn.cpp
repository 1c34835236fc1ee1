#include "services/appearance/core/pyramid/pyramid_cnn.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace farsight::appearance::pyramid {

namespace {

// Network input is the window's [0, 1] values centred on zero.
constexpr float kInputOffset = 0.5f;

float sigmoid(float z) { return 1.0f / (1.0f + std::exp(-z)); }

// im2col of C0 over `count` patch-shaped windows: row (p * R0 + r) * C0 + c
// holds the k x k x 3 input block at (r, c) of window p.
void im2colWindows(const float* const* window_rows, int count, int row_stride_floats, const CnnArchitecture& a,
                   FeatureMatrix& out) {
  const int k = a.c0_kernel;
  const int r0 = a.c0Rows();
  const int c0 = a.c0Cols();
  out.resize(static_cast<Eigen::Index>(count) * r0 * c0, 3 * k * k);
  for (int p = 0; p < count; ++p) {
    const float* base = window_rows[p];
    for (int r = 0; r < r0; ++r) {
      for (int c = 0; c < c0; ++c) {
        float* dst = out.row((static_cast<Eigen::Index>(p) * r0 + r) * c0 + c).data();
        for (int kr = 0; kr < k; ++kr) {
          const float* src = base + static_cast<std::ptrdiff_t>(r + kr) * row_stride_floats + 3 * c;
          for (int i = 0; i < 3 * k; ++i) *dst++ = src[i] - kInputOffset;
        }
      }
    }
  }
}

// Mean pooling of C0 maps (rows of h0 laid out as im2colWindows) into one
// row per window: ((i * S) + j) * maps + m.
void poolWindows(const FeatureMatrix& h0, int count, const CnnArchitecture& a, FeatureMatrix& s0) {
  const int r0 = a.c0Rows();
  const int c0 = a.c0Cols();
  const int pool = a.s0_pool;
  const int s = a.c1_kernel;
  const int maps = a.c0_maps;
  const float inv = 1.0f / static_cast<float>(pool * pool);
  s0.setZero(count, s * s * maps);
  for (int p = 0; p < count; ++p) {
    float* dst_row = s0.row(p).data();
    for (int i = 0; i < s; ++i) {
      for (int j = 0; j < s; ++j) {
        float* dst = dst_row + (i * s + j) * maps;
        for (int a_r = 0; a_r < pool; ++a_r) {
          for (int a_c = 0; a_c < pool; ++a_c) {
            const float* src = h0.row((static_cast<Eigen::Index>(p) * r0 + pool * i + a_r) * c0 + pool * j + a_c).data();
            for (int m = 0; m < maps; ++m) dst[m] += src[m] * inv;
          }
        }
      }
    }
  }
}

}  // namespace

Status CnnArchitecture::validate() const {
  if (input_rows < 2 || input_cols < 2 || input_rows > 64 || input_cols > 64) {
    return makeError("cnn.input_rows/input_cols: must be within 2..64");
  }
  if (c0_maps < 1 || c0_maps > 256) return makeError("cnn.c0_maps: must be within 1..256");
  if (c1_maps < 1 || c1_maps > 1024) return makeError("cnn.c1_maps: must be within 1..1024");
  if (c0_kernel < 1 || c0_kernel > input_rows || c0_kernel > input_cols) {
    return makeError("cnn.c0_kernel: must be within 1..input size");
  }
  if (s0_pool < 1) return makeError("cnn.s0_pool: must be >= 1");
  if (c0Rows() != c0Cols() || c0Rows() % s0_pool != 0 || c0Rows() / s0_pool != c1_kernel) {
    return makeError("cnn.c1_kernel: C1 must see the whole pooled map (square input, (input - c0_kernel + 1) / s0_pool == c1_kernel)");
  }
  return okStatus();
}

Status CnnWeights::validate() const {
  if (Status s = arch.validate(); !s) return s;
  const auto k = arch.c0_kernel;
  const auto k1 = arch.c1_kernel;
  if (c0_weights.rows() != arch.c0_maps || c0_weights.cols() != 3 * k * k) return makeError("cnn.c0_weights: wrong shape");
  if (c0_bias.size() != arch.c0_maps) return makeError("cnn.c0_bias: wrong size");
  if (c1_weights.rows() != arch.c1_maps || c1_weights.cols() != arch.c0_maps * k1 * k1) {
    return makeError("cnn.c1_weights: wrong shape");
  }
  if (c1_bias.size() != arch.c1_maps) return makeError("cnn.c1_bias: wrong size");
  if (output_weights.size() != arch.featureDim() + 1) return makeError("cnn.output_weights: wrong size");
  if (!c0_weights.allFinite() || !c0_bias.allFinite() || !c1_weights.allFinite() || !c1_bias.allFinite() ||
      !output_weights.allFinite()) {
    return makeError("cnn: weights not finite");
  }
  return okStatus();
}

CnnWeights initialCnnWeights(const CnnArchitecture& arch, std::uint32_t seed) {
  std::mt19937 rng(seed);
  auto glorot = [&rng](FeatureMatrix& w, int rows, int cols, int fan_in, int fan_out) {
    const float limit = std::sqrt(6.0f / static_cast<float>(fan_in + fan_out));
    std::uniform_real_distribution<float> u(-limit, limit);
    w.resize(rows, cols);
    for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = u(rng);
  };
  CnnWeights w;
  w.arch = arch;
  const int k = arch.c0_kernel;
  const int k1 = arch.c1_kernel;
  glorot(w.c0_weights, arch.c0_maps, 3 * k * k, 3 * k * k, arch.c0_maps * k * k);
  glorot(w.c1_weights, arch.c1_maps, arch.c0_maps * k1 * k1, arch.c0_maps * k1 * k1, arch.c1_maps);
  w.c0_bias = Eigen::VectorXf::Zero(arch.c0_maps);
  w.c1_bias = Eigen::VectorXf::Zero(arch.c1_maps);
  FeatureMatrix out;
  glorot(out, 1, arch.featureDim(), arch.featureDim(), 1);
  w.output_weights = Eigen::VectorXf::Zero(arch.featureDim() + 1);
  w.output_weights.head(arch.featureDim()) = out.row(0).transpose();
  return w;
}

Status CnnTrainingConfig::validate() const {
  if (Status s = arch.validate(); !s) return s;
  if (epochs < 1) return makeError("cnn_training.epochs: must be >= 1");
  if (batch_size < 1) return makeError("cnn_training.batch_size: must be >= 1");
  if (!(learning_rate > 0.0)) return makeError("cnn_training.learning_rate: must be > 0");
  if (!(momentum >= 0.0 && momentum < 1.0)) return makeError("cnn_training.momentum: must be within [0, 1)");
  if (!(weight_decay >= 0.0)) return makeError("cnn_training.weight_decay: must be >= 0");
  if (!(test_fraction >= 0.0 && test_fraction < 0.9)) return makeError("cnn_training.test_fraction: must be within [0, 0.9)");
  return okStatus();
}

namespace {

struct Forward {
  FeatureMatrix x_col, h0, s0, f;
  Eigen::VectorXf p;
};

void forwardPatches(const CnnWeights& w, const FeatureMatrix& patches, const std::vector<Eigen::Index>& rows,
                    Forward& fw) {
  const CnnArchitecture& a = w.arch;
  const int count = static_cast<int>(rows.size());
  std::vector<const float*> starts(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) starts[i] = patches.row(rows[i]).data();
  im2colWindows(starts.data(), count, 3 * a.input_cols, a, fw.x_col);
  fw.h0.noalias() = fw.x_col * w.c0_weights.transpose();
  fw.h0.rowwise() += w.c0_bias.transpose();
  fw.h0 = fw.h0.array().tanh().matrix();
  poolWindows(fw.h0, count, a, fw.s0);
  fw.f.noalias() = fw.s0 * w.c1_weights.transpose();
  fw.f.rowwise() += w.c1_bias.transpose();
  fw.f = fw.f.array().tanh().matrix();
  const int dim = a.featureDim();
  fw.p.resize(count);
  const Eigen::VectorXf z = fw.f * w.output_weights.head(dim);
  for (int i = 0; i < count; ++i) fw.p[i] = sigmoid(z[i] + w.output_weights[dim]);
}

CnnEvaluation evaluateRows(const CnnWeights& w, const PatchDataset& data, const std::vector<Eigen::Index>& rows) {
  CnnEvaluation e;
  if (rows.empty()) return e;
  Forward fw;
  std::int64_t wrong = 0, n_pos = 0, n_neg = 0, wrong_pos = 0, wrong_neg = 0;
  constexpr std::size_t kChunk = 256;
  for (std::size_t s = 0; s < rows.size(); s += kChunk) {
    std::vector<Eigen::Index> chunk(rows.begin() + static_cast<std::ptrdiff_t>(s),
                                    rows.begin() + static_cast<std::ptrdiff_t>(std::min(rows.size(), s + kChunk)));
    forwardPatches(w, data.patches, chunk, fw);
    for (std::size_t i = 0; i < chunk.size(); ++i) {
      const bool obstacle = data.obstacle[static_cast<std::size_t>(chunk[i])] != 0;
      const bool said = fw.p[static_cast<Eigen::Index>(i)] >= 0.5f;
      (obstacle ? n_pos : n_neg)++;
      if (said != obstacle) {
        ++wrong;
        (obstacle ? wrong_pos : wrong_neg)++;
      }
    }
  }
  e.error = static_cast<double>(wrong) / static_cast<double>(rows.size());
  const double ep = n_pos ? static_cast<double>(wrong_pos) / n_pos : 0.0;
  const double en = n_neg ? static_cast<double>(wrong_neg) / n_neg : 0.0;
  e.balanced_error = (n_pos && n_neg) ? 0.5 * (ep + en) : (n_pos ? ep : en);
  return e;
}

}  // namespace

CnnEvaluation evaluatePyramidCnn(const CnnWeights& weights, const PatchDataset& samples) {
  std::vector<Eigen::Index> rows(static_cast<std::size_t>(samples.size()));
  std::iota(rows.begin(), rows.end(), Eigen::Index{0});
  return evaluateRows(weights, samples, rows);
}

namespace {

Status validateTrainingData(const PatchDataset& data, const CnnArchitecture& a) {
  if (data.rows != a.input_rows || data.cols != a.input_cols || data.patches.cols() != a.input_rows * a.input_cols * 3) {
    return makeError("cnn_training: patches are not input_rows x input_cols x 3");
  }
  if (static_cast<std::size_t>(data.size()) != data.obstacle.size()) return makeError("cnn_training: one label per patch");
  if (!data.patches.allFinite()) return makeError("cnn_training: patches not finite");
  return okStatus();
}

// A shuffled test_fraction of the rows is held out; the rest split by class.
void splitSamples(const PatchDataset& data, double test_fraction, std::mt19937& rng, std::vector<Eigen::Index>& test,
                  std::vector<Eigen::Index>& pos, std::vector<Eigen::Index>& neg) {
  std::vector<Eigen::Index> all(static_cast<std::size_t>(data.size()));
  std::iota(all.begin(), all.end(), Eigen::Index{0});
  std::shuffle(all.begin(), all.end(), rng);
  const auto n_test = static_cast<std::size_t>(test_fraction * static_cast<double>(all.size()));
  test.assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n_test));
  for (std::size_t i = n_test; i < all.size(); ++i) {
    (data.obstacle[static_cast<std::size_t>(all[i])] ? pos : neg).push_back(all[i]);
  }
}

// Balanced epoch: the smaller class is cycled (N §IV-C keeps a constant ratio).
std::vector<Eigen::Index> balancedEpochOrder(std::vector<Eigen::Index>& pos, std::vector<Eigen::Index>& neg,
                                             std::mt19937& rng) {
  const std::size_t per_class = std::max(pos.size(), neg.size());
  std::shuffle(pos.begin(), pos.end(), rng);
  std::shuffle(neg.begin(), neg.end(), rng);
  std::vector<Eigen::Index> order;
  order.reserve(2 * per_class);
  for (std::size_t i = 0; i < per_class; ++i) {
    order.push_back(pos[i % pos.size()]);
    order.push_back(neg[i % neg.size()]);
  }
  std::shuffle(order.begin(), order.end(), rng);
  return order;
}

// The gradient at S0's output (d_s0) back through the mean pooling and C0's
// tanh, for a batch of b patches: d_h0 per C0 output row.
void backThroughPoolAndC0(const CnnArchitecture& a, const Forward& fw, const FeatureMatrix& d_s0, int b,
                          FeatureMatrix& d_h0) {
  const int r0 = a.c0Rows(), c0 = a.c0Cols(), pool = a.s0_pool, sk = a.c1_kernel, maps = a.c0_maps;
  d_h0.resize(fw.h0.rows(), fw.h0.cols());
  const float inv = 1.0f / static_cast<float>(pool * pool);
  for (int p = 0; p < b; ++p) {
    for (int r = 0; r < r0; ++r) {
      for (int c = 0; c < c0; ++c) {
        const Eigen::Index row = (static_cast<Eigen::Index>(p) * r0 + r) * c0 + c;
        const int i = r / pool, j = c / pool;
        const float* src = d_s0.row(p).data() + (i * sk + j) * maps;
        for (int m = 0; m < maps; ++m) {
          const float h = fw.h0(row, m);
          d_h0(row, m) = src[m] * inv * (1.0f - h * h);
        }
      }
    }
  }
}

// SGD with momentum; weight decay on the weights, not the biases.
struct Momentum {
  FeatureMatrix v0, v1;
  Eigen::VectorXf vb0, vb1, vo;

  explicit Momentum(const CnnWeights& w, const CnnArchitecture& a)
      : v0(FeatureMatrix::Zero(w.c0_weights.rows(), w.c0_weights.cols())),
        v1(FeatureMatrix::Zero(w.c1_weights.rows(), w.c1_weights.cols())),
        vb0(Eigen::VectorXf::Zero(a.c0_maps)),
        vb1(Eigen::VectorXf::Zero(a.c1_maps)),
        vo(Eigen::VectorXf::Zero(a.featureDim() + 1)) {}

  void step(CnnWeights& w, const FeatureMatrix& g0, const Eigen::VectorXf& gb0, const FeatureMatrix& g1,
            const Eigen::VectorXf& gb1, const Eigen::VectorXf& g_out, int dim, float lr, float mom, float decay) {
    v0 = mom * v0 - lr * (g0 + decay * w.c0_weights);
    v1 = mom * v1 - lr * (g1 + decay * w.c1_weights);
    vb0 = mom * vb0 - lr * gb0;
    vb1 = mom * vb1 - lr * gb1;
    Eigen::VectorXf go = g_out;
    go.head(dim) += decay * w.output_weights.head(dim);
    vo = mom * vo - lr * go;
    w.c0_weights += v0;
    w.c1_weights += v1;
    w.c0_bias += vb0;
    w.c1_bias += vb1;
    w.output_weights += vo;
  }
};

}  // namespace

Result<CnnTrainingResult> trainPyramidCnn(const PatchDataset& data, const CnnTrainingConfig& config) {
  if (Status s = config.validate(); !s) return s.error();
  const CnnArchitecture& a = config.arch;
  if (Status s = validateTrainingData(data, a); !s) return s.error();

  std::mt19937 rng(config.seed);
  std::vector<Eigen::Index> test, pos, neg;
  splitSamples(data, config.test_fraction, rng, test, pos, neg);
  if (pos.size() < 2 || neg.size() < 2) return makeError("cnn_training: need at least 2 training samples of each class");

  CnnTrainingResult result;
  CnnWeights& w = result.weights;
  w = initialCnnWeights(a, config.seed);
  const int dim = a.featureDim();
  Momentum momentum(w, a);
  const float lr = static_cast<float>(config.learning_rate);
  const float mom = static_cast<float>(config.momentum);
  const float decay = static_cast<float>(config.weight_decay);

  Forward fw;
  FeatureMatrix d_f, d_s0, d_h0;
  double last_loss = 0.0;
  for (int epoch = 0; epoch < config.epochs; ++epoch) {
    const std::vector<Eigen::Index> order = balancedEpochOrder(pos, neg, rng);
    double loss_sum = 0.0;
    for (std::size_t s = 0; s < order.size(); s += static_cast<std::size_t>(config.batch_size)) {
      std::vector<Eigen::Index> batch(order.begin() + static_cast<std::ptrdiff_t>(s),
                                      order.begin() + static_cast<std::ptrdiff_t>(
                                                          std::min(order.size(), s + static_cast<std::size_t>(config.batch_size))));
      const int b = static_cast<int>(batch.size());
      forwardPatches(w, data.patches, batch, fw);
      // Cross-entropy of the logistic unit: dL/dz = p - y.
      Eigen::VectorXf dz(b);
      for (int i = 0; i < b; ++i) {
        const float y = data.obstacle[static_cast<std::size_t>(batch[static_cast<std::size_t>(i)])] ? 1.0f : 0.0f;
        const float p = std::clamp(fw.p[i], 1e-7f, 1.0f - 1e-7f);
        loss_sum -= y * std::log(p) + (1.0f - y) * std::log(1.0f - p);
        dz[i] = (fw.p[i] - y) / static_cast<float>(b);
      }
      Eigen::VectorXf g_out(dim + 1);
      g_out.head(dim) = fw.f.transpose() * dz;
      g_out[dim] = dz.sum();
      // Through C1's tanh.
      d_f = (dz * w.output_weights.head(dim).transpose()).array() * (1.0f - fw.f.array().square());
      const FeatureMatrix g1 = d_f.transpose() * fw.s0;
      const Eigen::VectorXf gb1 = d_f.colwise().sum().transpose();
      d_s0.noalias() = d_f * w.c1_weights;
      backThroughPoolAndC0(a, fw, d_s0, b, d_h0);
      const FeatureMatrix g0 = d_h0.transpose() * fw.x_col;
      const Eigen::VectorXf gb0 = d_h0.colwise().sum().transpose();
      momentum.step(w, g0, gb0, g1, gb1, g_out, dim, lr, mom, decay);
    }
    last_loss = loss_sum / static_cast<double>(order.size());
  }
  if (Status s = w.validate(); !s) return makeError("cnn_training: diverged (" + s.error().message + ")");
  result.report.train_samples = static_cast<std::int64_t>(pos.size() + neg.size());
  result.report.test_samples = static_cast<std::int64_t>(test.size());
  result.report.train_loss = last_loss;
  const CnnEvaluation e = evaluateRows(w, data, test);
  result.report.test_error = e.error;
  result.report.test_balanced_error = e.balanced_error;
  return result;
}

Result<PyramidCnn> PyramidCnn::create(CnnWeights weights) {
  if (Status s = weights.validate(); !s) return s.error();
  return PyramidCnn(std::move(weights));
}

void PyramidCnn::computePatches(const FeatureMatrix& patches, FeatureMatrix& out) {
  std::vector<Eigen::Index> rows(static_cast<std::size_t>(patches.rows()));
  std::iota(rows.begin(), rows.end(), Eigen::Index{0});
  Forward fw;
  forwardPatches(weights_, patches, rows, fw);
  out = fw.f;
}

void PyramidCnn::computeBand(const cv::Mat& band, int row0, const int* col0, int count, FeatureMatrix& out,
                             int first_row) {
  if (count <= 0) return;
  const CnnArchitecture& a = weights_.arch;
  const int k = a.c0_kernel;
  const int pool = a.s0_pool;
  const int sk = a.c1_kernel;
  const int maps = a.c0_maps;
  const int r0 = a.c0Rows();
  // C0 once along the whole band (its columns are shared by overlapping
  // windows), then S0, then C1 at each window.
  const int w0 = band.cols - k + 1;
  if (w0 < a.c0Cols()) return;
  using Map = Eigen::Map<FeatureMatrix>;
  const auto grown = [](std::vector<float>& v, Eigen::Index n) {
    if (v.size() < static_cast<std::size_t>(n)) v.resize(static_cast<std::size_t>(n));
    return v.data();
  };
  const Eigen::Index positions = static_cast<Eigen::Index>(r0) * w0;
  Map im2col(grown(im2col_, positions * 3 * k * k), positions, 3 * k * k);
  for (int r = 0; r < r0; ++r) {
    for (int c = 0; c < w0; ++c) {
      float* dst = im2col.row(static_cast<Eigen::Index>(r) * w0 + c).data();
      for (int kr = 0; kr < k; ++kr) {
        const float* src = band.ptr<float>(row0 + r + kr) + 3 * c;
        for (int i = 0; i < 3 * k; ++i) *dst++ = src[i] - kInputOffset;
      }
    }
  }
  Map c0(grown(c0_, positions * maps), positions, maps);
  c0.noalias() = im2col * weights_.c0_weights.transpose();
  c0.rowwise() += weights_.c0_bias.transpose();
  c0 = c0.array().tanh().matrix();
  // S0 over the band: row i, column j (in pooled units), maps contiguous.
  const int s_rows = r0 / pool;
  const int s_cols = w0 / pool;
  const float inv = 1.0f / static_cast<float>(pool * pool);
  Map s0(grown(s0_, static_cast<Eigen::Index>(s_rows) * s_cols * maps), static_cast<Eigen::Index>(s_rows) * s_cols, maps);
  s0.setZero();
  for (int i = 0; i < s_rows; ++i) {
    for (int j = 0; j < s_cols; ++j) {
      float* dst = s0.row(static_cast<Eigen::Index>(i) * s_cols + j).data();
      for (int ar = 0; ar < pool; ++ar) {
        for (int ac = 0; ac < pool; ++ac) {
          const float* src = c0.row(static_cast<Eigen::Index>(pool * i + ar) * w0 + pool * j + ac).data();
          for (int m = 0; m < maps; ++m) dst[m] += src[m] * inv;
        }
      }
    }
  }
  Map c1_in(grown(c1_in_, static_cast<Eigen::Index>(count) * sk * sk * maps), count, sk * sk * maps);
  std::vector<int> odd;
  for (int wdx = 0; wdx < count; ++wdx) {
    const int c = col0[wdx];
    if (c % pool != 0 || c / pool + sk > s_cols) {
      odd.push_back(wdx);
      c1_in.row(wdx).setZero();
      continue;
    }
    float* dst = c1_in.row(wdx).data();
    for (int i = 0; i < sk; ++i) {
      const float* src = s0.row(static_cast<Eigen::Index>(i) * s_cols + c / pool).data();
      std::copy(src, src + sk * maps, dst + i * sk * maps);
    }
  }
  Map c1(grown(c1_out_, static_cast<Eigen::Index>(count) * a.c1_maps), count, a.c1_maps);
  c1.noalias() = c1_in * weights_.c1_weights.transpose();
  c1.rowwise() += weights_.c1_bias.transpose();
  out.middleRows(first_row, count) = c1.array().tanh().matrix();
  if (!odd.empty()) {
    // Windows off the pooling grid: one patch each.
    FeatureMatrix patches(static_cast<Eigen::Index>(odd.size()), a.input_rows * a.input_cols * 3);
    for (std::size_t i = 0; i < odd.size(); ++i) {
      copyWindow(band, row0, col0[odd[i]], a.input_rows, a.input_cols, patches.row(static_cast<Eigen::Index>(i)).data());
    }
    FeatureMatrix f;
    computePatches(patches, f);
    for (std::size_t i = 0; i < odd.size(); ++i) out.row(first_row + odd[i]) = f.row(static_cast<Eigen::Index>(i));
  }
}

}  // namespace farsight::appearance::pyramid
