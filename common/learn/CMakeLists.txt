# farsight::learn - the learners shared by the geometry classifier and the
# appearance learner (H §II.A): standardiser, MLP, scaled conjugate
# gradient, model and labelled-set files, the H §III.B baseline classifiers,
# cross-validation and OCD saliency. Pure: Eigen, OpenCV ml, Protobuf; no DDS.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core ml)

farsight_add_proto_library(learn_proto
  PROTOS proto/mlp_model.proto proto/labelled_set.proto)

farsight_add_library(learn
  SOURCES
    standardizer.cpp
    mlp.cpp
    scg.cpp
    labelled_set.cpp
    mlp_model.cpp
    model_io.cpp
    train.cpp
    classifier.cpp
    mlp_classifier.cpp
    opencv_classifiers.cpp
    density_classifiers.cpp
    cross_validation.cpp
    saliency.cpp
    synthetic.cpp
  PUBLIC_DEPS
    farsight::core farsight::grid farsight::learn_proto Eigen3::Eigen
  PRIVATE_DEPS
    opencv_core opencv_ml)
