zoo_add_plugin(giraffe
  SOURCES
    src/decoder.cpp
    src/dgcn.cpp
    src/giraffe.cpp
    src/graph.cpp
    src/plugin.cpp)
