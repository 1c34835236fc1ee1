# Unit tests of farsight::map_core: closed-form grids and clouds, the
# plain OcTree::insertPointCloud as the reference, map_server's and
# octomap-tools' reading of exports.
farsight_add_test(farsight-test-map-core
  SOURCES
    tiled_grid_test.cpp
    layers_test.cpp
    layered_map_test.cpp
    global_map_test.cpp
    snapshot_test.cpp
    export_test.cpp
    map_config_test.cpp
    frame_barrier_test.cpp
  DEPS farsight::map_core opencv_core opencv_imgcodecs yaml-cpp
  LABELS unit
  TIMEOUT 120)
target_compile_definitions(farsight-test-map-core PRIVATE
  FARSIGHT_CONVERT_OCTREE="/usr/bin/convert_octree")
