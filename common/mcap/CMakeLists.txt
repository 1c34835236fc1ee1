# farsight::mcap - MCAP file writer and reader (https://mcap.dev/spec); zstd from Debian, no DDS.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

farsight_add_library(mcap
  SOURCES mcap_encoding.cpp mcap_writer.cpp mcap_reader.cpp
  PUBLIC_DEPS farsight::core
  PRIVATE_DEPS PkgConfig::ZSTD)
