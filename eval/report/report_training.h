#pragma once
// The report's training sections, from each run's metrics.json "training"
// (eval::TrainingSummary): a table of how far each run trained (its best
// and its last epoch, and whether early stopping ended it) and
// learning-curves.svg (train and validation loss per epoch, one panel per
// run, since losses differ in scale between models); and the smoothness
// table (eval/metrics smoothness.h): lateral jerk and zig-zag share of
// each run's paths beside the ground truth's own.
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "report_columns.h"

namespace zoo::cli {

std::string training_markdown(const std::vector<Column>& columns);

// The header's sentence naming the runs whose [train] smoke_test marks
// them as smoke tests, not results ("" when there are none).
std::string smoke_test_sentence(const std::vector<Column>& columns);

// The convergence rule: a run that ends at its maximum epochs (not by early
// stopping) has converged when its last kConvergenceWindow epochs lowered
// the best validation loss by less than kConvergenceFall of the loss's
// whole fall since epoch 1 (a share, so it holds for losses of any scale
// or sign, such as a negative NLL).
constexpr int kConvergenceWindow = 5;
constexpr double kConvergenceFall = 0.01;
// That share (0 when the loss never fell below epoch 1's); nullopt with
// `window` epochs or fewer, or an epoch without validation.
std::optional<double> recent_fall(const std::vector<double>& val, int window);
// The report's cell: "yes (early stopping)", "yes (plateau: ...)" or a
// bold "no: still falling ...".
std::string convergence_cell(const RunMetrics& r);

// learning-curves.svg, or "" when no column has a recorded curve.
std::string learning_curves_figure(const Manifest& manifest, const std::vector<Column>& columns);

// The smoothness table; results.csv rows lateral_jerk and zigzag_share
// (protocol point / candidates, with the ground truth as a column).
std::string smoothness_markdown(const std::vector<Column>& columns, std::ostream& csv);

}  // namespace zoo::cli
