# The offline evaluations on simulator runs (sim + stereo + geometry cores in
# one process): slower than the per-core tests, seconds rather than ms.
farsight_add_test(offline_geometry_eval_test
  SOURCES tall_grass_test.cpp
  DEPS farsight::offline_geometry_eval
  LABELS unit
  TIMEOUT 300)
