# Unit tests of farsight::stereo_core. The Middlebury accuracy test reads
# FARSIGHT_DATA_DIR (set by farsight_add_test) and skips when the data is absent.
farsight_add_test(stereo_core_test
  SOURCES
    ground_plane_test.cpp
    point_cloud_test.cpp
    stereo_pipeline_test.cpp
    pfm_io_test.cpp
    stereo_config_test.cpp
    stereo_head_test.cpp
    middlebury_accuracy_test.cpp
  DEPS farsight::stereo_core
  LABELS unit stereo
  TIMEOUT 300)

# Ground plane on simulator frames of a planar world (sim and stereo cores in
# one process, tools/offline).
farsight_add_test(stereo_sim_plane_test
  SOURCES ground_plane_sim_test.cpp
  DEPS farsight::offline_pipeline
  LABELS unit
  TIMEOUT 120)
