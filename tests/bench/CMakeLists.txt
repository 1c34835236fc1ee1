# Benchmarks (tests/bench/README.md lists them): built with the project, not
# run by ctest. Two conventions:
#  - Google Benchmark where the figure is a time per iteration
#    (farsight_add_benchmark: --benchmark_* flags, its table or JSON);
#  - a CLI main() printing key=value lines where the figure is a ratio
#    against a baseline measured in the same run.
# Benchmarks may link the simulator and other services' cores; no core links them.

function(farsight_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  farsight_add_executable(${name} SOURCES ${ARG_SOURCES} DEPS ${ARG_DEPS} benchmark::benchmark)
endfunction()

# --- Google Benchmark: time per iteration ---------------------------------

# Render time of one head (left + right) at 320x240 and 640x480, one thread.
farsight_add_benchmark(farsight-bench-sim-render
  SOURCES sim_render_bench.cpp
  DEPS farsight::sim_core)

# The H learner's update throughput (samples/s, against issue #7's target and
# H's figure) and per-frame prediction, on simulator frames.
farsight_add_benchmark(farsight-bench-histogram
  SOURCES histogram_bench.cpp
  DEPS farsight::appearance_core farsight::offline_near_geometry farsight::training_frames farsight::learn CLI11::CLI11)

# --- key=value: ratios against a baseline in one run ----------------------

# Bus round trip and throughput over loopback next to ddsperf and the bare C API.
farsight_add_executable(farsight-bench-bus
  SOURCES bus_bench.cpp
  DEPS farsight::runtime)

# The stereo service's per-frame path next to bare cv::StereoSGBM.
farsight_add_executable(farsight-bench-stereo-service
  SOURCES stereo_service_bench.cpp
  DEPS farsight::stereo_dds farsight::sim_dds opencv_calib3d opencv_imgproc)

# Stereo stage timings next to bare cv::StereoSGBM.
farsight_add_executable(farsight-bench-stereo
  SOURCES stereo_bench.cpp
  DEPS farsight::stereo_core)

# The geometry core's per-head step on simulator stereo clouds: both
# pass-through rules side by side, J's RBF-SVM next to its look-up table.
farsight_add_executable(farsight-bench-geometry
  SOURCES geometry_bench.cpp
  DEPS farsight::geometry_core farsight::offline_pipeline opencv_imgproc CLI11::CLI11)

# GlobalMap insertion next to OcTree::insertPointCloud; one frame's fusion.
farsight_add_executable(farsight-bench-map
  SOURCES map_bench.cpp map_synthetic_scene.cpp
  DEPS farsight::map_core)

# D* Lite replanning next to A* from scratch on a large seeded grid.
farsight_add_executable(farsight-bench-planner
  SOURCES planner_bench.cpp
  DEPS farsight::planner_core)

# MLP classification time per frame next to the RBF SVM's.
farsight_add_executable(farsight-bench-learn
  SOURCES learn_bench.cpp
  DEPS farsight::learn opencv_core CLI11::CLI11)


# The N learners' cycle per stage and accuracy per range band, n-rbf beside n-cnn.
farsight_add_executable(farsight-bench-pyramid
  SOURCES pyramid_bench.cpp
  DEPS farsight::appearance_pyramid farsight::training_frames farsight::config yaml-cpp CLI11::CLI11
    opencv_imgcodecs opencv_imgproc)
