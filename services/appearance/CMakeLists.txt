# farsight-appearance: core/ is the pure algorithm library (no DDS); the DDS
# adapter and app are added by their own folders when they land.
add_subdirectory(core)
foreach(part dds app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
