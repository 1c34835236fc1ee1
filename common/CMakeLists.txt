# Shared libraries, one concept each:
#   core     - Result<T>, version; no third-party dependencies
#   config   - YAML files into Config structs, errors naming the key (no DDS: cores use it too)
#   bus      - RAII C++ layer over the Cyclone DDS C API (the only code that calls dds_*)
#   runtime  - config, logging, lifecycle, signals, health: what every service binary runs on
#   grid     - cell indices of the odom/map grids and the cost scale (H 0-255, Nav2, OccupancyGrid)
#   files    - durable atomic file writes (snapshots, persisted state)
#   spatial  - pose history (pose at a sensor stamp) and frame helpers; Eigen only
#   convert  - bus messages of shared ROS types <-> cv::Mat / Eigen, for services' dds/ adapters
#   robot_frames - the pose estimate and tf_static from the bus (services placing data in map)
#   learn    - MLP + SCG, baseline classifiers, cross-validation, saliency, model/data-set files (no DDS)
#   mcap     - MCAP recording files: writer and reader (zstd chunks, indexes, summary); no DDS
farsight_add_library(core INTERFACE)
target_include_directories(farsight_core INTERFACE ${PROJECT_BINARY_DIR}/generated)

add_subdirectory(config)
add_subdirectory(bus)
add_subdirectory(runtime)
add_subdirectory(grid)
add_subdirectory(spatial)
add_subdirectory(disparity)
add_subdirectory(files)
add_subdirectory(convert)
add_subdirectory(robot_frames)
add_subdirectory(learn)
add_subdirectory(mcap)
