// The rhino plugin: RHINO's topology builder, hypergraph encoder and model,
// each registered in its own .cpp (ZOO_REGISTER).
#include <zoo/plugin.h>

ZOO_PLUGIN("rhino", "0.1.0", "RHINO: hypergraph-based multi-modal motion generator",
           zoo::no_other_components)
