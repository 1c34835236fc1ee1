# One folder per service: core/ (pure algorithms, no DDS), dds/ (message
# adapters), app/ (main). Folders are added as their services land.
set(FARSIGHT_SERVICES echo sim stereo replay appearance)
foreach(service IN LISTS FARSIGHT_SERVICES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${service}/CMakeLists.txt)
    add_subdirectory(${service})
  endif()
endforeach()
