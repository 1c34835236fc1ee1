farsight_add_executable(farsight
  SOURCES
    main.cpp
    cmd_demo.cpp
    cmd_eval_stereo.cpp
    cmd_health.cpp
    cmd_sim_snapshot.cpp
  DEPS farsight::runtime farsight::sim_core farsight::stereo_core opencv_imgcodecs)
