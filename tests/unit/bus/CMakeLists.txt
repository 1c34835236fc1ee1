farsight_add_test(bus_tests
  SOURCES bus_test.cpp wire_format_test.cpp validation_test.cpp
  DEPS farsight::bus farsight::test_support
  LABELS unit)
