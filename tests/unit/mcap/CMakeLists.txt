farsight_add_test(mcap_tests
  SOURCES mcap_test.cpp
  DEPS farsight::mcap
  LABELS unit)
