farsight_add_executable(farsight
  SOURCES
    main.cpp
    cmd_demo.cpp
    cmd_health.cpp
  DEPS farsight::runtime)
