zoo_add_plugin(giraffe
  SOURCES
    src/behavior_graph.cpp
    src/decoder.cpp
    src/dgcn.cpp
    src/giraffe.cpp
    src/graph.cpp
    src/plugin.cpp)
