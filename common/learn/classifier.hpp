#pragma once
// One small interface for the classifiers compared in H §III.B / Fig. 4:
// train on labelled feature vectors, predict a class per vector. Every
// implementation standardises its inputs with a Standardizer fitted on the
// training data (this base class does it), so they are compared on equal
// terms. Not thread safe during train(); predict() is const and safe to call
// concurrently on a trained classifier.
#include <string>

#include <Eigen/Core>

#include "common/core/result.hpp"
#include "common/learn/standardizer.hpp"

namespace farsight::learn {

class Classifier {
 public:
  virtual ~Classifier() = default;

  // Short stable name used in tables and key=value output ("mlp_h10", "svm_rbf").
  virtual std::string name() const = 0;
  // One line about the trained model ("support_vectors=712"); empty if nothing to say.
  virtual std::string summary() const { return {}; }

  // Trains on raw features (rows = samples) and labels in [0, K), K = the
  // largest label + 1; replaces any earlier model. Errors: sizes disagree,
  // fewer than 2 samples, a negative label, non-finite features, or the
  // implementation's own failure.
  Status train(const Eigen::MatrixXd& features, const Eigen::VectorXi& labels);
  // The class of each row. Errors: not trained, wrong column count, non-finite features.
  Result<Eigen::VectorXi> predict(const Eigen::MatrixXd& features) const;

  bool trained() const { return trained_; }
  int classCount() const { return class_count_; }

 protected:
  // Inputs here are standardised.
  virtual Status trainStandardised(const Eigen::MatrixXd& inputs, const Eigen::VectorXi& labels, int class_count) = 0;
  virtual Eigen::VectorXi predictStandardised(const Eigen::MatrixXd& inputs) const = 0;

 private:
  Standardizer standardizer_;
  int class_count_ = 0;
  bool trained_ = false;
};

}  // namespace farsight::learn
