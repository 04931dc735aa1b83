zoo_add_plugin(baselines
  SOURCES
    src/constant_velocity.cpp
    src/plugin.cpp
    src/vlstm.cpp)
