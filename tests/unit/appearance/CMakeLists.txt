# Unit tests of farsight::appearance_core: closed-form geometry, counting,
# synthetic two-colour scenes.
farsight_add_test(appearance_core_test
  SOURCES
    frame_io_test.cpp
    ground_and_labels_test.cpp
    placement_test.cpp
    evaluation_test.cpp
    j_learners_test.cpp
    h_learner_test.cpp
    combined_learner_test.cpp
    cell_fusion_test.cpp
    label_certainty_test.cpp
    horizon_prior_test.cpp
    superpixel_smoothing_test.cpp
    frame_assembly_test.cpp
    appearance_pipeline_test.cpp
  DEPS farsight::appearance_core farsight::offline_near_geometry opencv_imgcodecs
  LABELS unit
  TIMEOUT 120)
