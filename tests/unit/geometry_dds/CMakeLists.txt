farsight_add_test(geometry_dds_test
  SOURCES geometry_messages_test.cpp
  DEPS farsight::geometry_dds
  LABELS unit)
