farsight_add_test(runtime_tests
  SOURCES config_test.cpp runtime_test.cpp
  DEPS farsight::runtime farsight::test_support
  LABELS unit)
