# farsight::files - durable atomic whole-file writes.
farsight_add_library(files SOURCES atomic_file.cpp PUBLIC_DEPS farsight::core)
