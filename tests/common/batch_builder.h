#pragma once
// Hand-made batches for model tests: the SDK's own helper (installed for
// plugin authors, zoo/testing/batch_builder.h).
#include <torch/torch.h>

#include <zoo/testing/batch_builder.h>

namespace zoo::test {
using zoo::testing::put_vehicle;
}  // namespace zoo::test
