farsight_add_library(geometry_dds
  SOURCES geometry_messages.cpp geometry_service.cpp
  PUBLIC_DEPS farsight::geometry_core farsight::learn farsight::runtime farsight::convert farsight::spatial
  PRIVATE_DEPS farsight::files)
target_compile_definitions(farsight_geometry_dds PRIVATE
  FARSIGHT_DEFAULT_GEOMETRY_MODEL="${PROJECT_SOURCE_DIR}/models/geometry_mlp.pb")
