// The breakdown by the target's maneuver (DESIGN §7) end to end: metrics.json
// holds every metric per label (L, K, R) and report.md / results.csv show
// them, with the same numbers.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <zoo/json.h>

#include "tiny_experiment.h"

using zoo::test::slurp;

TEST(Breakdown, MetricsJsonAndTheReportByManeuver) {
  zoo::test::Tiny f;
  const auto out = f.dir.path / "runs";
  ASSERT_EQ(f.zoo("run " + f.experiment.string() + " --out " + out.string()).code, 0);
  const zoo::JsonValue m = zoo::parse_json(slurp(out / "cv/metrics.json"), "cv");
  const zoo::JsonValue& by = m.at("by_maneuver", "cv");
  double windows = 0;
  for (const auto& [label, scores] : by.object)
    windows += scores.at("windows", label).number;
  EXPECT_EQ(windows, m.at("windows", "cv").number);  // every scored window has one label
  ASSERT_TRUE(by.has("K"));
  const double k10 = by.at("K", "cv").at("rmse", "cv").at("10", "cv").number;
  const std::string md = slurp(out / "report.md");
  EXPECT_NE(md.find("## RMSE (m), point prediction, by the target's maneuver"), std::string::npos)
      << md;
  EXPECT_NE(md.find(fmt::format("| K, 1.0 s (10) | {:.3f} |", k10)), std::string::npos) << md;
  EXPECT_NE(slurp(out / "results.csv").find(fmt::format("rmse_K,point,10,{:.6g},", k10)),
            std::string::npos);
}
