# Unit tests, one folder per library or service core.
set(FARSIGHT_UNIT_TEST_DIRS bus runtime convert spatial sim stereo learn geometry geometry_dds appearance appearance_pyramid map planner offline sim_test)
foreach(dir IN LISTS FARSIGHT_UNIT_TEST_DIRS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
