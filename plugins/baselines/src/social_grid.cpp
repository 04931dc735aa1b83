#include "social_grid.h"

#include <ATen/ATen.h>

#include <zoo/slots.h>

namespace zoo::baselines {

at::Tensor social_grid_cells(const Batch& batch, const SocialGridOptions& o) {
  const LastObserved lo = last_observed(batch);
  const int64_t B = lo.position.size(0), N = lo.position.size(1);
  auto opts_long = at::TensorOptions().dtype(at::kLong).device(lo.position.device());
  // The lane column of each slot, in slot order (slots.h).
  auto lane = at::tensor({1, 1, 1, 0, 0, 0, 2, 2, 2}, opts_long).unsqueeze(0);  // [1, N]
  auto offset = lo.position - lo.position.select(1, 0).unsqueeze(1);            // [B, N, 2]
  auto dx = offset.select(-1, 0);                                               // [B, N]
  auto row = at::floor(dx / o.cell + static_cast<double>(o.length) / 2.0).to(at::kLong);
  auto is_target = at::arange(N, opts_long).unsqueeze(0) == 0;  // [1, N]
  auto valid = batch.agent_mask & lo.seen & lo.seen.select(1, 0).unsqueeze(1) & ~is_target &
               (row >= 0) & (row < o.length);                                        // [B, N]
  auto cell = at::where(valid, lane * o.length + row, at::full({}, -1, opts_long));  // [B, N]

  // Nearest wins: slot i loses to a valid slot j in the same cell that is
  // nearer (or as near with a lower slot index).
  auto distance = offset.norm(2, -1);  // [B, N]
  auto same = (cell.unsqueeze(2) == cell.unsqueeze(1)) & valid.unsqueeze(2) & valid.unsqueeze(1);
  auto index = at::arange(N, opts_long);
  auto nearer = (distance.unsqueeze(1) < distance.unsqueeze(2)) |
                ((distance.unsqueeze(1) == distance.unsqueeze(2)) &
                 (index.view({1, 1, N}) < index.view({1, N, 1})));  // [B, i, j]: j beats i
  auto loses = (same & nearer).any(-1);                             // [B, N]
  (void)B;
  return at::where(loses, at::full({}, -1, opts_long), cell);
}

namespace {

at::Tensor is_target_slot(const at::Tensor& cells) {
  return at::arange(cells.size(1), cells.options()).unsqueeze(0) == 0;  // [1, N]
}

}  // namespace

at::Tensor encoded_slots(const at::Tensor& cells) {
  return (cells >= 0) | is_target_slot(cells);
}

at::Tensor cells_with_target(const at::Tensor& cells, int64_t length) {
  return at::where(is_target_slot(cells),
                   at::full({}, length + target_row(length), cells.options()), cells);
}

Schema social_grid_schema() {
  return Schema()
      .integer("grid_length", 13, 1, 256, "grid cells along the road; at least 5 with conv pooling")
      .positive("grid_cell", 4.572, "m per grid cell (15 ft)");
}

SocialGridOptions social_grid_options(const Options& in) {
  return SocialGridOptions{in.integer("grid_length"), in.number("grid_cell")};
}

namespace {

// Each slot's values [B, N, D] at its cell [B, N] (-1: none) of C cells per
// window -> [B, C, D], zeros in empty cells: copied (at most one slot a
// cell) or summed.
at::Tensor values_at_cells(const at::Tensor& values, const at::Tensor& cells, int64_t C, bool sum) {
  const int64_t B = values.size(0), N = values.size(1), D = values.size(2);
  auto flat_cells = cells.flatten();                                  // [B N]
  auto in_grid = (flat_cells >= 0).nonzero().squeeze(-1);             // [G]
  auto window = at::div(in_grid, N, "floor");                         // [G]
  auto slot_of = window * C + flat_cells.index_select(0, in_grid);    // [G]: row b * C + cell
  auto picked = values.reshape({B * N, D}).index_select(0, in_grid);  // [G, D]
  auto grid = at::zeros({B * C, D}, values.options());
  return (sum ? grid.index_add(0, slot_of, picked) : grid.index_copy(0, slot_of, picked))
      .view({B, C, D});
}

}  // namespace

at::Tensor grid_values(const at::Tensor& values, const at::Tensor& cells, int64_t length) {
  return values_at_cells(values, cells, 3 * length, false);
}

at::Tensor social_tensor(const at::Tensor& encodings, const at::Tensor& cells, int64_t length) {
  const int64_t B = encodings.size(0), H = encodings.size(2);
  return grid_values(encodings, cells, length).view({B, 3, length, H}).permute({0, 3, 2, 1});
}

at::Tensor metric_grid_cells(const Batch& batch, const MetricGridOptions& o) {
  const LastObserved lo = last_observed(batch);
  const int64_t N = lo.position.size(1), n = o.cells;
  auto opts_long = at::TensorOptions().dtype(at::kLong).device(lo.position.device());
  const double c = o.size / static_cast<double>(n), half = static_cast<double>(n) / 2.0;
  auto offset = lo.position - lo.position.select(1, 0).unsqueeze(1);    // [B, N, 2]
  auto row = at::floor(offset.select(-1, 0) / c + half).to(at::kLong);  // [B, N]
  auto column = at::floor(offset.select(-1, 1) / c + half).to(at::kLong);
  auto is_target = at::arange(N, opts_long).unsqueeze(0) == 0;  // [1, N]
  auto valid = batch.agent_mask & lo.seen & lo.seen.select(1, 0).unsqueeze(1) & ~is_target &
               (row >= 0) & (row < n) & (column >= 0) & (column < n);  // [B, N]
  return at::where(valid, row * n + column, at::full({}, -1, opts_long));
}

at::Tensor social_tensor_sum(const at::Tensor& encodings, const at::Tensor& cells,
                             int64_t cells_per_side) {
  const int64_t B = encodings.size(0), H = encodings.size(2), n = cells_per_side;
  return values_at_cells(encodings, cells, n * n, true)
      .view({B, n, n, H})
      .permute({0, 3, 1, 2});  // [B, H, rows, columns]
}

Schema metric_grid_schema() {
  return Schema()
      .integer("metric_cells", 8, 1, 256, "metric grid: cells per side (N0; grid = \"metric\")")
      .positive("metric_size", 2.0, "metric grid: m on a side of the neighbourhood");
}

MetricGridOptions metric_grid_options(const Options& in) {
  return MetricGridOptions{in.integer("metric_cells"), in.number("metric_size")};
}

}  // namespace zoo::baselines
