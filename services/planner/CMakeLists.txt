# farsight-planner: core/ is the pure planning and path-following library (no
# DDS); dds/ adapts it to the bus and app/ holds main().
add_subdirectory(core)
foreach(part dds app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
