#pragma once
// The Recording type is part of the SDK (a reader plugin produces one):
// zoo/recording.h.
#include <zoo/recording.h>
