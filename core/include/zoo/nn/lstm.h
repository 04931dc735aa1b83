#pragma once
// A single-layer torch LSTM run for `steps` steps on an input that is the
// same at every step (a decoder fed one code per sequence): the caller
// projects the input once, and the loop does only the hidden-state product.
// The parameters stay those of torch::nn::LSTM (layer 0, gate order i, f,
// g, o), so a checkpoint does not depend on which path ran. This header
// includes torch; the SDK's other headers do not.
#include <cstdint>

#include <torch/nn/modules/rnn.h>

namespace zoo::nn {

// The input part of the gates, W_ih x + b_ih + b_hh [R, 4H], for x [R, D].
torch::Tensor lstm_input_gates(const torch::nn::LSTM& lstm, const torch::Tensor& x);

// Hidden states [R, steps, H] of `lstm` (one layer, zero initial state)
// with input gates `gates` [R, 4H] at every step: the same numbers as
// lstm(x.unsqueeze(1).expand(R, steps, D)) up to float rounding.
torch::Tensor lstm_unroll(const torch::nn::LSTM& lstm, const torch::Tensor& gates, int64_t steps);

}  // namespace zoo::nn
