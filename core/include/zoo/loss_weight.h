#pragma once
// An optional loss term (Model::loss; a scalar without gradient, not
// logged): how many units the loss's mean divides by in this batch, where
// that is not the windows (V-LSTM's masked MSE: the observed future
// frames). Data-parallel ranks weight their gradients by it, so that
// together they take the step one process takes on the whole batch
// (Trainer::set_process_group); without it a rank's weight is its windows.
namespace zoo {

inline constexpr const char* kLossWeightTerm = "_weight";

}  // namespace zoo
