farsight_add_test(convert_tests
  SOURCES convert_test.cpp
  DEPS farsight::convert
  LABELS unit)
