add_subdirectory(offline)
add_subdirectory(train)
add_subdirectory(farsight)
