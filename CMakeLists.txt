cmake_minimum_required(VERSION 3.25)
project(farsight VERSION 0.1.0
  DESCRIPTION "Self-supervised long-range terrain traversability on Cyclone DDS"
  LANGUAGES C CXX)  # C: idlc emits C sources (CYCLONEDDS.md)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(FarsightTargets)
include(GoogleTest)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

if(FARSIGHT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(CycloneDDS 0.10 REQUIRED CONFIG)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
find_package(Protobuf 3.21 REQUIRED)  # model files, data sets, snapshots

# Version and build identity shown by every binary's --version.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE FARSIGHT_GIT_DESCRIBE
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT FARSIGHT_GIT_DESCRIBE)
  set(FARSIGHT_GIT_DESCRIBE "unknown")
endif()
configure_file(common/core/version.hpp.in ${PROJECT_BINARY_DIR}/generated/common/core/version.hpp @ONLY)

enable_testing()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(tools)
add_subdirectory(tests)
