# farsight::geometry_core: cells, ray traces and H's eight features, J's voxel
# density grid and its RBF-SVM look-up table, H eq. 5-8 confidence, bumper-
# adapted lethality, the MLP cell classifier. Pure algorithms: Eigen, OpenCV ml; no DDS header.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core ml)

farsight_add_library(geometry_core
  SOURCES
    geometry_config.cpp
    confidence.cpp
    geometry_frame_processor.cpp
    voxel_classifier.cpp
    lethal_threshold.cpp
    cell_classifier.cpp
    cell_costing.cpp
  PUBLIC_DEPS
    farsight::core farsight::grid farsight::config farsight::learn Eigen3::Eigen opencv_core opencv_ml)
target_compile_definitions(farsight_geometry_core PRIVATE
  FARSIGHT_DEFAULT_GEOMETRY_MODEL="${PROJECT_SOURCE_DIR}/models/geometry_mlp.pb")
# The ray traces are the hot path: optimise fully even in RelWithDebInfo.
target_compile_options(farsight_geometry_core PRIVATE $<$<CONFIG:RelWithDebInfo,Release>:-O3>)
