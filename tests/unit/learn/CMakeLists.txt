# Unit tests of farsight::learn on seeded synthetic data with closed-form
# expectations (STYLE.md §7). Quick: the whole binary runs in a few seconds.
farsight_add_test(farsight-test-learn
  SOURCES
    standardizer_test.cpp
    mlp_test.cpp
    scg_test.cpp
    train_test.cpp
    model_io_test.cpp
    classifiers_test.cpp
    cross_validation_test.cpp
    saliency_test.cpp
  DEPS farsight::learn
  LABELS unit
  TIMEOUT 120)
