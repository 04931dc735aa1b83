// The plugin's entry: its manifest. ZOO_PLUGIN records the zoo ABI and
// LibTorch versions this was built with; zoo refuses the plugin when they
// differ from its own. Nothing here needs editing: the name comes from
// CMakeLists.txt, and each model registers itself in its own .cpp
// (ZOO_REGISTER at the end of model.cpp). A second model is a second pair
// of files, added to the SOURCES in CMakeLists.txt.
#include <zoo/plugin.h>

ZOO_PLUGIN(ZOO_MODEL_NAME, "0.1.0", "an out-of-tree model plugin", zoo::no_other_components)
