zoo_add_plugin(baselines
  SOURCES
    src/constant_velocity.cpp
    src/last_observed.cpp
    src/plugin.cpp
    src/vlstm.cpp)
