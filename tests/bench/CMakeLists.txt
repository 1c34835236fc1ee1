# Benchmarks: binaries and scripts that print figures next to their baseline.
# They are built with the project but not run by ctest (see `make bench`).
farsight_add_executable(farsight-bench-bus
  SOURCES bus_bench.cpp
  DEPS farsight::runtime)

farsight_add_executable(farsight-bench-stereo-service
  SOURCES stereo_service_bench.cpp
  DEPS farsight::stereo_dds farsight::sim_dds opencv_calib3d opencv_imgproc)
