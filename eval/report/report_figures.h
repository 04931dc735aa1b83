#pragma once
// The report's figures (SVG, svg.h), drawn from the same columns as its
// tables: RMSE against horizon per protocol, as in the paper's comparison
// and ablation figures, and the lateral RMSE as grouped bars, as in its
// sensitivity figures (one bar per column at each horizon).
#include <string>
#include <utility>
#include <vector>

#include "report_columns.h"

namespace zoo::cli {

// (file name, SVG text) of every figure: rmse-point.svg, rmse-best-of-K.svg
// and rmse-mean-of-K.svg where the runs have that protocol, lateral-rmse.svg.
std::vector<std::pair<std::string, std::string>> report_figures(const Manifest& manifest,
                                                                const std::vector<Column>& columns);

}  // namespace zoo::cli
