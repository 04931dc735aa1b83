// The mapaware plugin: predictors that read the road context (Batch::lanes),
// each registered in its own .cpp (ZOO_REGISTER).
#include <zoo/plugin.h>

ZOO_PLUGIN("mapaware", "0.1.0", "road-aware predictors on Batch::lanes (GameFormer, MultiPath++)",
           zoo::no_other_components)
