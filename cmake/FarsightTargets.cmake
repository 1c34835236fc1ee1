# Project-wide target helpers: one place for the language standard, warnings,
# sanitizers and the farsight::<lib> alias convention (STYLE.md §8).

option(FARSIGHT_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(FARSIGHT_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

# Applies the standard, warnings and sanitizer flags to one target.
function(farsight_target_defaults target)
  get_target_property(_type ${target} TYPE)
  if(_type STREQUAL "INTERFACE_LIBRARY")
    return()
  endif()
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
      -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wnull-dereference
      -Wimplicit-fallthrough>
    $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra>)
  if(FARSIGHT_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# farsight_add_library(<name> [STATIC|INTERFACE] SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Creates farsight_<name> with the alias farsight::<name>; headers are found
# from the repository root (#include "common/bus/reader.hpp").
function(farsight_add_library name)
  cmake_parse_arguments(ARG "INTERFACE" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target farsight_${name})
  if(ARG_INTERFACE)
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC_DEPS})
  else()
    add_library(${target} STATIC ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    farsight_target_defaults(${target})
  endif()
  add_library(farsight::${name} ALIAS ${target})
endfunction()

# farsight_add_executable(<name> SOURCES ... DEPS ...)
function(farsight_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  farsight_target_defaults(${name})
endfunction()

# farsight_add_test(<name> SOURCES ... DEPS ... [LABELS ...] [TIMEOUT s])
# A GoogleTest executable registered with ctest, one ctest test per TEST().
# Every test gets the loopback Cyclone DDS config so nothing leaves `lo`.
# LABELS takes one label (see the note at gtest_discover_tests).
function(farsight_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  farsight_target_defaults(${name})
  # One variable only: gtest_discover_tests flattens list-valued properties.
  # Binaries and data are found from paths compiled into test_support.
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 60
    PROPERTIES
      LABELS "${ARG_LABELS}"
      TIMEOUT ${ARG_TIMEOUT}
      ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/dds/loopback.xml")
endfunction()
