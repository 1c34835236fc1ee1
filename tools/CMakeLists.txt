add_subdirectory(farsight)
