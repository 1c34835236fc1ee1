# Helpers shared by unit, integration and system tests.
farsight_add_library(test_support
  SOURCES binary_path.cpp shell_command.cpp test_domain.cpp
  PUBLIC_DEPS CycloneDDS::ddsc farsight::runtime farsight::bus)
target_compile_definitions(farsight_test_support PRIVATE
  FARSIGHT_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}"
  FARSIGHT_BIN_DIR_DEFAULT="${PROJECT_BINARY_DIR}/bin")
