// The giraffe plugin: GIRAFFE's agent graph, DGCN encoder, decoder and
// model, each registered in its own .cpp (ZOO_REGISTER).
#include <zoo/plugin.h>

ZOO_PLUGIN("giraffe", "0.1.0", "GIRAFFE: graph-based multi-modal trajectory predictor",
           zoo::no_other_components)
