#include "common/learn/model_io.hpp"

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "common/learn/synthetic.hpp"
#include "common/learn/train.hpp"

namespace farsight::learn {
namespace {

namespace fs = std::filesystem;

class ModelIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("farsight_learn_io_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static MlpModel smallModel() {
    TrainConfig config;
    config.hidden_units = 3;
    config.iterations = 10;
    config.seed = 77;
    return train(makeRingsSet(10, 1, 0.2, 8), config).value().model;
  }

  fs::path dir_;
};

TEST_F(ModelIo, ModelRoundTripsExactly) {
  const MlpModel model = smallModel();
  const fs::path path = dir_ / "model.pb";
  ASSERT_TRUE(saveMlpModel(model, path).ok());
  auto loaded = loadMlpModel(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->mlp.weights(), model.mlp.weights());
  EXPECT_EQ(loaded->mlp.hiddenCount(), 3);
  EXPECT_EQ(loaded->standardizer.mean(), model.standardizer.mean());
  EXPECT_EQ(loaded->standardizer.stddev(), model.standardizer.stddev());
  EXPECT_EQ(loaded->input_names, model.input_names);
  EXPECT_EQ(loaded->class_names, model.class_names);
  EXPECT_EQ(loaded->class_costs, model.class_costs);
  EXPECT_EQ(loaded->training.seed, 77u);
  EXPECT_EQ(loaded->training.data_set, model.training.data_set);
  EXPECT_EQ(loaded->training.iterations, model.training.iterations);
  EXPECT_EQ(loaded->training.error, model.training.error);
  EXPECT_EQ(loaded->training.training_error_pct, model.training.training_error_pct);
  const Eigen::MatrixXf probe = Eigen::MatrixXf::Random(20, 3) * 4.0f;
  EXPECT_EQ(loaded->costs(probe).value(), model.costs(probe).value());

  auto bytes = serializeMlpModel(model);
  ASSERT_TRUE(bytes.ok());
  EXPECT_EQ(parseMlpModel(*bytes).value().mlp.weights(), model.mlp.weights());
}

TEST_F(ModelIo, LabelledSetRoundTrips) {
  LabelledSet set = makeRingsSet(5, 2, 0.2, 9);
  set.samples[0].weight = 0.25;
  set.samples[1].weight = 0.0;
  set.samples[2].source = "hand:run3 frame 17";
  const fs::path path = dir_ / "cells.pb";
  ASSERT_TRUE(saveLabelledSet(set, path).ok());
  auto loaded = loadLabelledSet(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->name, set.name);
  EXPECT_EQ(loaded->feature_names, set.feature_names);
  EXPECT_EQ(loaded->class_names, set.class_names);
  ASSERT_EQ(loaded->size(), set.size());
  for (int i = 0; i < set.size(); ++i) {
    EXPECT_EQ(loaded->samples[i].features, set.samples[i].features);
    EXPECT_EQ(loaded->samples[i].label, set.samples[i].label);
    EXPECT_EQ(loaded->samples[i].weight, set.samples[i].weight);
    EXPECT_EQ(loaded->samples[i].source, set.samples[i].source);
  }
  EXPECT_EQ(loaded->samples[3].weight, 1.0);  // absent on the wire means 1
}

TEST_F(ModelIo, MissingFileSaysSo) {
  auto m = loadMlpModel(dir_ / "nope.pb");
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message.find("cannot open"), std::string::npos) << m.error().message;
  EXPECT_NE(m.error().message.find("nope.pb"), std::string::npos);
  auto s = loadLabelledSet(dir_ / "nope.pb");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("cannot open"), std::string::npos);
  EXPECT_FALSE(saveMlpModel(smallModel(), dir_ / "no_such_dir" / "m.pb").ok());
}

TEST_F(ModelIo, WrongVersionIsRejected) {
  proto::MlpModel m = toProto(smallModel());
  m.set_format_version(kMlpModelFormatVersion + 1);
  auto r = fromProto(m);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("format_version 2"), std::string::npos) << r.error().message;
  proto::LabelledSet s = toProto(makeRingsSet(2, 0, 0.2, 1));
  s.set_format_version(0);  // e.g. a message written without a version
  EXPECT_FALSE(fromProto(s).ok());

  const fs::path path = dir_ / "future.pb";
  std::ofstream(path, std::ios::binary) << m.SerializeAsString();
  auto loaded = loadMlpModel(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find("future.pb"), std::string::npos);
}

TEST_F(ModelIo, SizeMismatchesAreRejected) {
  const proto::MlpModel good = toProto(smallModel());
  proto::MlpModel m = good;
  m.mutable_weights()->RemoveLast();
  auto r = fromProto(m);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("weights"), std::string::npos) << r.error().message;

  m = good;
  m.set_hidden_count(4);
  EXPECT_FALSE(fromProto(m).ok());
  m = good;
  m.add_input_names("extra");
  r = fromProto(m);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("input_names"), std::string::npos) << r.error().message;
  m = good;
  m.mutable_class_costs()->RemoveLast();
  EXPECT_FALSE(fromProto(m).ok());
  m = good;
  m.mutable_standardizer()->mutable_mean()->RemoveLast();
  EXPECT_FALSE(fromProto(m).ok());

  proto::LabelledSet s = toProto(makeRingsSet(2, 0, 0.2, 1));
  s.mutable_samples(1)->add_features(3.0);
  auto set = fromProto(s);
  ASSERT_FALSE(set.ok());
  EXPECT_NE(set.error().message.find("samples[1].features"), std::string::npos) << set.error().message;
  s = toProto(makeRingsSet(2, 0, 0.2, 1));
  s.mutable_samples(0)->set_label(4);
  EXPECT_FALSE(fromProto(s).ok());
}

TEST_F(ModelIo, GarbageIsNotAModel) {
  const fs::path path = dir_ / "garbage.pb";
  std::ofstream(path, std::ios::binary) << "\xff\xff\xff\xff not a protobuf";
  EXPECT_FALSE(loadMlpModel(path).ok());
  EXPECT_FALSE(loadLabelledSet(path).ok());
}

TEST_F(ModelIo, InvalidContentIsNotSaved) {
  LabelledSet set = makeRingsSet(2, 0, 0.2, 1);
  set.feature_names.push_back("x");  // duplicate name and size mismatch
  EXPECT_FALSE(saveLabelledSet(set, dir_ / "bad.pb").ok());
  EXPECT_FALSE(fs::exists(dir_ / "bad.pb"));
  MlpModel model = smallModel();
  model.class_costs.pop_back();
  EXPECT_FALSE(saveMlpModel(model, dir_ / "bad_model.pb").ok());
}

}  // namespace
}  // namespace farsight::learn
