# farsight::map_core: the map-fusion service's algorithms without DDS:
# tiled cost layers merged per H §II.C, the OctoMap global map, snapshots and
# export. farsight::map_proto: the snapshot format (Protobuf).
find_package(octomap 1.9 REQUIRED)
find_package(ZLIB REQUIRED)  # crc32 of snapshot files
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs)  # costmap.png

farsight_add_proto_library(map_proto PROTOS proto/map_snapshot.proto)

farsight_add_library(map_core
  SOURCES
    cell_layers.cpp
    layered_map.cpp
    global_map.cpp
    octree_compare.cpp
    snapshot_store.cpp
    map_export.cpp
    map_config.cpp
    frame_barrier.cpp
    publish_window.cpp
  PUBLIC_DEPS
    farsight::core farsight::config farsight::files farsight::grid farsight::map_proto Eigen3::Eigen octomap
  PRIVATE_DEPS
    ZLIB::ZLIB opencv_core opencv_imgproc opencv_imgcodecs)
