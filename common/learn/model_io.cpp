#include "common/learn/model_io.hpp"

#include <fstream>
#include <sstream>

namespace farsight::learn {
namespace {

Eigen::VectorXd toVector(const google::protobuf::RepeatedField<double>& field) {
  Eigen::VectorXd v(field.size());
  for (int i = 0; i < field.size(); ++i) v(i) = field.Get(i);
  return v;
}

template <typename Vector>
void appendTo(const Vector& v, google::protobuf::RepeatedField<double>* field) {
  field->Reserve(static_cast<int>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) field->Add(v(i));
}

Result<std::string> readFile(const std::filesystem::path& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(std::string(what) + " " + path.string() + ": cannot open (missing or unreadable)");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) return makeError(std::string(what) + " " + path.string() + ": read error");
  return bytes.str();
}

Status writeFile(const std::string& bytes, const std::filesystem::path& path, const char* what) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return makeError(std::string(what) + " " + path.string() + ": cannot open for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return makeError(std::string(what) + " " + path.string() + ": write error");
  return okStatus();
}

Error prefixed(const std::filesystem::path& path, const Error& e) { return makeError(path.string() + ": " + e.message); }

}  // namespace

proto::MlpModel toProto(const MlpModel& model) {
  proto::MlpModel m;
  m.set_format_version(kMlpModelFormatVersion);
  for (const auto& n : model.input_names) m.add_input_names(n);
  for (const auto& n : model.class_names) m.add_class_names(n);
  appendTo(model.standardizer.mean(), m.mutable_standardizer()->mutable_mean());
  appendTo(model.standardizer.stddev(), m.mutable_standardizer()->mutable_stddev());
  m.set_input_count(static_cast<std::uint32_t>(model.mlp.inputCount()));
  m.set_hidden_count(static_cast<std::uint32_t>(model.mlp.hiddenCount()));
  m.set_output_count(static_cast<std::uint32_t>(model.mlp.outputCount()));
  appendTo(model.mlp.weights(), m.mutable_weights());
  for (double c : model.class_costs) m.add_class_costs(c);
  auto* t = m.mutable_training();
  t->set_seed(model.training.seed);
  t->set_data_set(model.training.data_set);
  t->set_sample_count(static_cast<std::uint32_t>(model.training.sample_count));
  t->set_hidden_units(static_cast<std::uint32_t>(model.training.hidden_units));
  t->set_weight_decay(model.training.weight_decay);
  t->set_iterations(static_cast<std::uint32_t>(model.training.iterations));
  t->set_error(model.training.error);
  t->set_error_per_sample(model.training.error_per_sample);
  t->set_training_error_pct(model.training.training_error_pct);
  return m;
}

Result<MlpModel> fromProto(const proto::MlpModel& m) {
  if (m.format_version() != kMlpModelFormatVersion) {
    return makeError("model format_version " + std::to_string(m.format_version()) + ", this build reads version " +
                     std::to_string(kMlpModelFormatVersion));
  }
  const auto inputs = static_cast<int>(m.input_count());
  const auto hidden = static_cast<int>(m.hidden_count());
  const auto outputs = static_cast<int>(m.output_count());
  auto mlp = Mlp::create(inputs, hidden, outputs);
  if (!mlp) return makeError("model sizes: " + mlp.error().message);
  if (m.weights_size() != Mlp::weightCount(inputs, hidden, outputs)) {
    return makeError("model weights: " + std::to_string(m.weights_size()) + " values, sizes " +
                     std::to_string(inputs) + "x" + std::to_string(hidden) + "x" + std::to_string(outputs) +
                     " need " + std::to_string(Mlp::weightCount(inputs, hidden, outputs)));
  }
  if (auto st = mlp->setWeights(toVector(m.weights())); !st) return makeError("model weights: " + st.error().message);
  auto standardizer = Standardizer::fromMoments(toVector(m.standardizer().mean()), toVector(m.standardizer().stddev()));
  if (!standardizer) return makeError("model " + standardizer.error().message);

  MlpModel model;
  model.input_names.assign(m.input_names().begin(), m.input_names().end());
  model.class_names.assign(m.class_names().begin(), m.class_names().end());
  model.standardizer = std::move(*standardizer);
  model.mlp = std::move(*mlp);
  model.class_costs.assign(m.class_costs().begin(), m.class_costs().end());
  const auto& t = m.training();
  model.training.seed = t.seed();
  model.training.data_set = t.data_set();
  model.training.sample_count = static_cast<int>(t.sample_count());
  model.training.hidden_units = static_cast<int>(t.hidden_units());
  model.training.weight_decay = t.weight_decay();
  model.training.iterations = static_cast<int>(t.iterations());
  model.training.error = t.error();
  model.training.error_per_sample = t.error_per_sample();
  model.training.training_error_pct = t.training_error_pct();
  if (auto st = model.validate(); !st) return st.error();
  return model;
}

proto::LabelledSet toProto(const LabelledSet& set) {
  proto::LabelledSet m;
  m.set_format_version(kLabelledSetFormatVersion);
  m.set_name(set.name);
  for (const auto& n : set.feature_names) m.add_feature_names(n);
  for (const auto& n : set.class_names) m.add_class_names(n);
  m.mutable_samples()->Reserve(set.size());
  for (const auto& s : set.samples) {
    auto* out = m.add_samples();
    out->mutable_features()->Add(s.features.begin(), s.features.end());
    out->set_label(s.label);
    if (s.weight != 1.0) out->set_weight(s.weight);
    out->set_source(s.source);
    if (s.origin) {
      auto* o = out->mutable_origin();
      o->set_stamp_s(s.origin->stamp_s);
      o->set_x_m(s.origin->x_m);
      o->set_y_m(s.origin->y_m);
    }
  }
  return m;
}

Result<LabelledSet> fromProto(const proto::LabelledSet& m) {
  if (m.format_version() != kLabelledSetFormatVersion) {
    return makeError("labelled set format_version " + std::to_string(m.format_version()) +
                     ", this build reads version " + std::to_string(kLabelledSetFormatVersion));
  }
  LabelledSet set;
  set.name = m.name();
  set.feature_names.assign(m.feature_names().begin(), m.feature_names().end());
  set.class_names.assign(m.class_names().begin(), m.class_names().end());
  set.samples.reserve(static_cast<std::size_t>(m.samples_size()));
  for (const auto& s : m.samples()) {
    LabelledSample sample;
    sample.features.assign(s.features().begin(), s.features().end());
    sample.label = s.label();
    sample.weight = s.has_weight() ? s.weight() : 1.0;
    sample.source = s.source();
    if (s.has_origin()) sample.origin = SampleOrigin{s.origin().stamp_s(), s.origin().x_m(), s.origin().y_m()};
    set.samples.push_back(std::move(sample));
  }
  if (auto st = set.validate(); !st) return st.error();
  return set;
}

Result<std::string> serializeMlpModel(const MlpModel& model) {
  if (auto st = model.validate(); !st) return st.error();
  std::string bytes;
  if (!toProto(model).SerializeToString(&bytes)) return makeError("model: protobuf serialisation failed");
  return bytes;
}

Result<MlpModel> parseMlpModel(const std::string& bytes) {
  proto::MlpModel m;
  if (!m.ParseFromString(bytes)) return makeError("model: not a valid MlpModel protobuf message");
  return fromProto(m);
}

Status saveMlpModel(const MlpModel& model, const std::filesystem::path& path) {
  auto bytes = serializeMlpModel(model);
  if (!bytes) return prefixed(path, bytes.error());
  return writeFile(*bytes, path, "model");
}

Result<MlpModel> loadMlpModel(const std::filesystem::path& path) {
  auto bytes = readFile(path, "model");
  if (!bytes) return bytes.error();
  auto model = parseMlpModel(*bytes);
  if (!model) return prefixed(path, model.error());
  return model;
}

Status saveLabelledSet(const LabelledSet& set, const std::filesystem::path& path) {
  if (auto st = set.validate(); !st) return prefixed(path, st.error());
  std::string bytes;
  if (!toProto(set).SerializeToString(&bytes)) return makeError(path.string() + ": protobuf serialisation failed");
  return writeFile(bytes, path, "labelled set");
}

Result<LabelledSet> loadLabelledSet(const std::filesystem::path& path) {
  auto bytes = readFile(path, "labelled set");
  if (!bytes) return bytes.error();
  proto::LabelledSet m;
  if (!m.ParseFromString(*bytes)) return makeError(path.string() + ": not a valid LabelledSet protobuf message");
  auto set = fromProto(m);
  if (!set) return prefixed(path, set.error());
  return set;
}

}  // namespace farsight::learn
