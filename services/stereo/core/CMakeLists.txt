# farsight::stereo_core: disparity, point cloud and ground plane for one
# stereo head. Pure algorithms: OpenCV, Eigen, farsight::config (YAML); no DDS header.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs calib3d ximgproc)

farsight_add_library(stereo_core
  SOURCES
    stereo_pipeline.cpp
    pfm_io.cpp
    middlebury_eval.cpp
    point_cloud.cpp
    ground_plane.cpp
    stereo_config.cpp
    stereo_head.cpp
  PUBLIC_DEPS
    farsight::core farsight::config farsight::disparity Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d
  PRIVATE_DEPS
    opencv_imgcodecs opencv_ximgproc)

target_compile_definitions(farsight_stereo_core PRIVATE
  FARSIGHT_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
