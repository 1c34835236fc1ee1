# farsight::appearance_pyramid - N's learner (Hadsell et al. RSS 2007):
# distance-normalised pyramid, RBF / CNN window features, online logistic
# regression with balanced ring buffers, quad-tree label propagation.
# Pure algorithms: Eigen, OpenCV, protobuf (model file); no DDS header.
farsight_add_proto_library(appearance_pyramid_proto PROTOS pyramid_model.proto)

farsight_add_library(appearance_pyramid
  SOURCES
    pyramid_geometry.cpp
    distance_pyramid.cpp
    rbf_features.cpp
    pyramid_cnn.cpp
    view_quad_tree.cpp
    balanced_ring_buffers.cpp
    online_logistic.cpp
    pyramid_model.cpp
    pyramid_learner.cpp
    pyramid_learner_config.cpp
  PUBLIC_DEPS
    farsight::core farsight::grid Eigen3::Eigen opencv_core
  PRIVATE_DEPS
    farsight::appearance_pyramid_proto farsight::config opencv_imgproc)
target_include_directories(farsight_appearance_pyramid PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(farsight_appearance_pyramid PRIVATE
  FARSIGHT_DEFAULT_PYRAMID_MODEL="${PROJECT_SOURCE_DIR}/models/pyramid_model.pb")
# The window features are the hot path (>= 15 Hz at 320x240 on one core).
target_compile_options(farsight_appearance_pyramid PRIVATE $<$<CONFIG:RelWithDebInfo,Release>:-O3>)
