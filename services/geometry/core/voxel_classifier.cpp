#include "services/geometry/core/voxel_classifier.hpp"

#include <algorithm>
#include <cmath>

namespace farsight::geometry {
namespace {

constexpr int kLutFileVersion = 1;
// Largest table compile() builds (nodes multiplied): 64 MB of floats.
constexpr std::size_t kMaxLutNodes = std::size_t{1} << 24;

float clamp01(double v) { return std::isfinite(v) ? static_cast<float>(std::clamp(v, 0.0, 1.0)) : 0.0f; }

}  // namespace

Status VoxelFeatureScale::validate() const {
  if (!(std::isfinite(max_height_m) && max_height_m > 0.0)) return makeError("scale.max_height_m: must be > 0");
  if (!(std::isfinite(max_passes) && max_passes > 0.0)) return makeError("scale.max_passes: must be > 0");
  return okStatus();
}

std::array<float, kVoxelFeatureCount> VoxelFeatureScale::scale(const VoxelFeatures& f) const {
  return {clamp01(f[kRhoMax]), clamp01(f[kRhoSecond]), clamp01(f[kHeightRhoMax] / max_height_m),
          clamp01(f[kHeightRhoSecond] / max_height_m),
          clamp01(std::log1p(std::max(0.0, static_cast<double>(f[kPassesRhoMax]))) / std::log1p(max_passes))};
}

Status VoxelSvmConfig::validate() const {
  if (!(std::isfinite(c) && c > 0.0)) return makeError("c: must be > 0");
  if (!(std::isfinite(gamma) && gamma > 0.0)) return makeError("gamma: must be > 0");
  if (max_iterations < 1) return makeError("max_iterations: must be >= 1");
  if (!(std::isfinite(epsilon) && epsilon > 0.0)) return makeError("epsilon: must be > 0");
  return scale.validate();
}

VoxelSvm::VoxelSvm(cv::Ptr<cv::ml::SVM> svm, const VoxelSvmConfig& config, float sign)
    : svm_(std::move(svm)), config_(config), sign_(sign) {}

Result<VoxelSvm> VoxelSvm::train(std::span<const VoxelFeatures> features,
                                 std::span<const std::uint8_t> non_traversable, const VoxelSvmConfig& config) {
  if (Status st = config.validate(); !st) return st.error();
  if (features.size() != non_traversable.size()) {
    return makeError("voxel SVM: " + std::to_string(features.size()) + " feature vectors but " +
                     std::to_string(non_traversable.size()) + " labels");
  }
  const int n = static_cast<int>(features.size());
  cv::Mat samples(n, kVoxelFeatureCount, CV_32F);
  cv::Mat responses(n, 1, CV_32S);
  int positives = 0;
  for (int i = 0; i < n; ++i) {
    const VoxelFeatures& f = features[static_cast<std::size_t>(i)];
    for (int d = 0; d < kVoxelFeatureCount; ++d) {
      if (!std::isfinite(f[static_cast<std::size_t>(d)])) {
        return makeError("voxel SVM: sample " + std::to_string(i) + " has a non-finite " +
                         std::string(kVoxelFeatureNames[static_cast<std::size_t>(d)]));
      }
    }
    const std::uint8_t label = non_traversable[static_cast<std::size_t>(i)];
    if (label > 1) return makeError("voxel SVM: label " + std::to_string(i) + " is " + std::to_string(label) + ", not 0 or 1");
    const auto s = config.scale.scale(f);
    std::copy(s.begin(), s.end(), samples.ptr<float>(i));
    responses.at<int>(i) = label;
    positives += label;
  }
  if (positives == 0 || positives == n) return makeError("voxel SVM: needs samples of both classes");

  cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
  svm->setType(cv::ml::SVM::C_SVC);
  svm->setKernel(cv::ml::SVM::RBF);
  svm->setC(config.c);
  svm->setGamma(config.gamma);
  svm->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, config.max_iterations,
                                        config.epsilon));
  try {
    if (!svm->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, responses))) {
      return makeError("voxel SVM: training failed");
    }
  } catch (const cv::Exception& e) {
    return makeError(std::string("voxel SVM: ") + e.what());
  }
  // Orient the decision value: OpenCV makes it positive for the class it
  // sorted first; find out on a training sample rather than rely on that.
  cv::Mat labels, raw;
  svm->predict(samples, labels);
  svm->predict(samples, raw, cv::ml::StatModel::RAW_OUTPUT);
  float sign = 1.0f;
  for (int i = 0; i < n; ++i) {
    const float value = raw.at<float>(i);
    if (value == 0.0f) continue;
    const bool positive_class = labels.at<float>(i) > 0.5f;
    sign = (value > 0.0f) == positive_class ? 1.0f : -1.0f;
    break;
  }
  return VoxelSvm(std::move(svm), config, sign);
}

void VoxelSvm::marginsScaled(const cv::Mat& scaled_rows, std::vector<float>& margins) const {
  cv::Mat raw;
  svm_->predict(scaled_rows, raw, cv::ml::StatModel::RAW_OUTPUT);
  margins.resize(static_cast<std::size_t>(raw.rows));
  for (int i = 0; i < raw.rows; ++i) margins[static_cast<std::size_t>(i)] = sign_ * raw.at<float>(i);
}

float VoxelSvm::margin(const VoxelFeatures& features) const {
  const auto s = config_.scale.scale(features);
  cv::Mat row(1, kVoxelFeatureCount, CV_32F, const_cast<float*>(s.data()));
  return sign_ * svm_->predict(row, cv::noArray(), cv::ml::StatModel::RAW_OUTPUT);
}

int VoxelSvm::supportVectorCount() const { return svm_->getSupportVectors().rows; }

Status VoxelLutConfig::validate() const {
  std::size_t total = 1;
  for (int d = 0; d < kVoxelFeatureCount; ++d) {
    if (nodes[static_cast<std::size_t>(d)] < 2) {
      return makeError("nodes: " + std::string(kVoxelFeatureNames[static_cast<std::size_t>(d)]) + " needs >= 2 nodes");
    }
    total *= static_cast<std::size_t>(nodes[static_cast<std::size_t>(d)]);
  }
  if (total > kMaxLutNodes) return makeError("nodes: at most " + std::to_string(kMaxLutNodes) + " in all");
  return okStatus();
}

VoxelLut::VoxelLut(const VoxelFeatureScale& scale, const std::array<int, kVoxelFeatureCount>& nodes,
                   std::vector<float> table)
    : scale_(scale), nodes_(nodes), table_(std::move(table)) {
  std::size_t stride = 1;
  for (int d = kVoxelFeatureCount - 1; d >= 0; --d) {
    stride_[static_cast<std::size_t>(d)] = stride;
    stride *= static_cast<std::size_t>(nodes_[static_cast<std::size_t>(d)]);
  }
}

Result<VoxelLut> VoxelLut::compile(const VoxelSvm& svm, const VoxelLutConfig& config) {
  if (Status st = config.validate(); !st) return st.error();
  std::size_t total = 1;
  for (int n : config.nodes) total *= static_cast<std::size_t>(n);
  // Every node's scaled coordinates, in table order (the last axis fastest).
  cv::Mat rows(static_cast<int>(total), kVoxelFeatureCount, CV_32F);
  for (std::size_t i = 0; i < total; ++i) {
    std::size_t rest = i;
    float* row = rows.ptr<float>(static_cast<int>(i));
    for (int d = kVoxelFeatureCount - 1; d >= 0; --d) {
      const auto n = static_cast<std::size_t>(config.nodes[static_cast<std::size_t>(d)]);
      row[d] = static_cast<float>(rest % n) / static_cast<float>(n - 1);
      rest /= n;
    }
  }
  std::vector<float> table;
  svm.marginsScaled(rows, table);
  return VoxelLut(svm.config().scale, config.nodes, std::move(table));
}

float VoxelLut::margin(const VoxelFeatures& features) const {
  const auto s = scale_.scale(features);
  std::array<float, kVoxelFeatureCount> weight{};
  std::size_t base = 0;
  for (std::size_t d = 0; d < kVoxelFeatureCount; ++d) {
    const float x = s[d] * static_cast<float>(nodes_[d] - 1);
    const int i = std::min(static_cast<int>(x), nodes_[d] - 2);
    weight[d] = x - static_cast<float>(i);
    base += static_cast<std::size_t>(i) * stride_[d];
  }
  float sum = 0.0f;
  for (unsigned corner = 0; corner < (1u << kVoxelFeatureCount); ++corner) {
    float w = 1.0f;
    std::size_t index = base;
    for (std::size_t d = 0; d < kVoxelFeatureCount; ++d) {
      if (corner & (1u << d)) {
        w *= weight[d];
        index += stride_[d];
      } else {
        w *= 1.0f - weight[d];
      }
    }
    sum += w * table_[index];
  }
  return sum;
}

Status VoxelLut::save(const std::string& path) const {
  try {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    if (!fs.isOpened()) return makeError(path + ": cannot write the voxel look-up table");
    fs << "farsight_voxel_lut_version" << kLutFileVersion;
    fs << "max_height_m" << scale_.max_height_m;
    fs << "max_passes" << scale_.max_passes;
    fs << "nodes" << std::vector<int>(nodes_.begin(), nodes_.end());
    fs << "table" << cv::Mat(1, static_cast<int>(table_.size()), CV_32F, const_cast<float*>(table_.data()));
  } catch (const cv::Exception& e) {
    return makeError(path + ": " + e.what());
  }
  return okStatus();
}

Result<VoxelLut> VoxelLut::load(const std::string& path) {
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) return makeError(path + ": cannot read the voxel look-up table");
    int version = 0;
    fs["farsight_voxel_lut_version"] >> version;
    if (version != kLutFileVersion) {
      return makeError(path + ": voxel look-up table version " + std::to_string(version) + ", expected " +
                       std::to_string(kLutFileVersion));
    }
    VoxelFeatureScale scale;
    fs["max_height_m"] >> scale.max_height_m;
    fs["max_passes"] >> scale.max_passes;
    if (Status st = scale.validate(); !st) return makeError(path + ": " + st.error().message);
    const cv::FileNode nodes = fs["nodes"];
    if (!nodes.isSeq() || nodes.size() != kVoxelFeatureCount) return makeError(path + ": nodes must have 5 entries");
    VoxelLutConfig config;
    for (int d = 0; d < kVoxelFeatureCount; ++d) config.nodes[static_cast<std::size_t>(d)] = static_cast<int>(nodes[d]);
    if (Status st = config.validate(); !st) return makeError(path + ": " + st.error().message);
    cv::Mat table;
    fs["table"] >> table;
    std::size_t total = 1;
    for (int n : config.nodes) total *= static_cast<std::size_t>(n);
    if (table.type() != CV_32F || table.total() != total) {
      return makeError(path + ": table must hold " + std::to_string(total) + " floats");
    }
    std::vector<float> values(table.begin<float>(), table.end<float>());
    if (!std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); })) {
      return makeError(path + ": table has non-finite values");
    }
    return VoxelLut(scale, config.nodes, std::move(values));
  } catch (const cv::Exception& e) {
    return makeError(path + ": " + e.what());
  }
}

}  // namespace farsight::geometry
