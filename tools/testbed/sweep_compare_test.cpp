// The paired comparison of swept values, on hand-made grids and outcomes whose ratios are known:
// pairing by scenario, seed and the other swept values; the geometric mean and its 2 SE range;
// unpaired runs; comparison.csv, the terminal text and index.html's table.
#include "tools/testbed/sweep_compare.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "tools/testbed/sweep_html.hpp"

namespace testbed::cli {
namespace {

RunOutcome Finished(double ate, RunStatus status = RunStatus::kPassed) {
  RunOutcome o;
  o.status = status;
  o.metrics["ate_rmse_m"] = std::to_string(ate);
  return o;
}

RunOutcome Errored() {
  RunOutcome o;
  o.status = RunStatus::kError;
  return o;
}

SweepRun GridRun(const std::string& scenario, unsigned long long seed,
                 std::vector<std::pair<std::string, std::string>> set) {
  return SweepRun{scenario + "__" + std::to_string(seed), scenario, "/s/" + scenario, seed,
                  std::move(set)};
}

// Scenarios a and b, seeds 1 and 2, key k: "base" then "new" (plus a constant); b's seed-2 run
// of "new" errored.
struct TwoScenarios {
  SweepGrid grid;
  std::vector<RunOutcome> outcomes;
  TwoScenarios() {
    grid.swept_keys = {"k"};
    const double base[2][2] = {{0.10, 0.20}, {0.10, 0.30}};
    const double now[2][2] = {{0.05, 0.40}, {0.10, -1.0}};
    const char* scenarios[2] = {"a.yaml", "b.yaml"};
    for (int s = 0; s < 2; ++s) {
      for (int seed = 1; seed <= 2; ++seed) {
        for (const char* v : {"base", "new"}) {
          grid.runs.push_back(GridRun(scenarios[s], seed, {{"k", v}, {"c", "7"}}));
          const bool is_new = std::string(v) == "new";
          const double ate = is_new ? now[s][seed - 1] : base[s][seed - 1];
          outcomes.push_back(ate < 0.0 ? Errored() : Finished(ate));
        }
      }
    }
    // a, seed 1: both with map precision; the new run failed an expectation.
    outcomes[0].metrics["map_precision_2"] = "0.9";
    outcomes[1].metrics["map_precision_2"] = "0.95";
    outcomes[1].status = RunStatus::kExpectationFailed;
  }
};

TEST(SweepCompare, PairsEachValueWithTheFirstOnTheSameScenarioAndSeed) {
  const TwoScenarios t;
  const std::vector<PairedComparison> c = CompareSweptValues(t.grid, t.outcomes);
  ASSERT_EQ(c.size(), 3u);  // a, b, all
  const double ln2 = std::log(2.0);

  EXPECT_EQ(c[0].scenario, "a.yaml");
  EXPECT_EQ(c[0].key, "k");
  EXPECT_EQ(c[0].baseline, "base");
  EXPECT_EQ(c[0].value, "new");
  EXPECT_EQ(c[0].pairs, 2);
  EXPECT_EQ(c[0].unpaired, 0);
  EXPECT_DOUBLE_EQ(c[0].ate_baseline_mean_m, 0.15);
  EXPECT_DOUBLE_EQ(c[0].ate_mean_m, 0.225);
  EXPECT_EQ(c[0].lower, 1);
  // Ratios 0.5 and 2: log mean 0; sample sd sqrt(2) ln 2, so the mean's SE is ln 2.
  EXPECT_NEAR(c[0].ratio_geomean, 1.0, 1e-12);
  ASSERT_TRUE(c[0].ratio_range_valid);
  EXPECT_NEAR(c[0].ratio_low, std::exp(-2.0 * ln2), 1e-12);
  EXPECT_NEAR(c[0].ratio_high, std::exp(2.0 * ln2), 1e-12);
  EXPECT_EQ(c[0].passed_baseline, 2);
  EXPECT_EQ(c[0].passed, 1);
  EXPECT_EQ(c[0].precision_pairs, 1);
  EXPECT_DOUBLE_EQ(c[0].precision_baseline_mean, 0.9);
  EXPECT_DOUBLE_EQ(c[0].precision_mean, 0.95);

  EXPECT_EQ(c[1].scenario, "b.yaml");
  EXPECT_EQ(c[1].pairs, 1);
  EXPECT_EQ(c[1].unpaired, 1);
  EXPECT_NEAR(c[1].ratio_geomean, 1.0, 1e-12);
  EXPECT_FALSE(c[1].ratio_range_valid);  // one pair has no spread to measure

  EXPECT_FALSE(c[0].overall);
  EXPECT_FALSE(c[1].overall);
  EXPECT_EQ(c[2].scenario, "all");
  EXPECT_TRUE(c[2].overall);
  EXPECT_EQ(c[2].pairs, 3);
  EXPECT_EQ(c[2].unpaired, 1);
  // Logs -ln 2, ln 2, 0: mean 0, sample sd ln 2, SE ln 2 / sqrt(3).
  EXPECT_NEAR(c[2].ratio_geomean, 1.0, 1e-12);
  EXPECT_NEAR(c[2].ratio_low, std::exp(-2.0 * ln2 / std::sqrt(3.0)), 1e-12);
  EXPECT_NEAR(c[2].ratio_high, std::exp(2.0 * ln2 / std::sqrt(3.0)), 1e-12);
}

TEST(SweepCompare, HoldsTheOtherSweptKeysFixed) {
  // One scenario and seed, k in {1, 2} x m in {x, y}: k halves the ATE, m doubles it.
  SweepGrid grid;
  grid.swept_keys = {"k", "m"};
  std::vector<RunOutcome> outcomes;
  for (const char* k : {"1", "2"}) {
    for (const char* m : {"x", "y"}) {
      grid.runs.push_back(GridRun("a.yaml", 1, {{"k", k}, {"m", m}}));
      outcomes.push_back(
          Finished((std::string(k) == "2" ? 0.05 : 0.1) * (std::string(m) == "y" ? 2.0 : 1.0)));
    }
  }
  const std::vector<PairedComparison> c = CompareSweptValues(grid, outcomes);
  ASSERT_EQ(c.size(), 4u);  // k: a, all; m: a, all
  EXPECT_EQ(c[1].key, "k");
  EXPECT_EQ(c[1].value, "2");
  EXPECT_EQ(c[1].pairs, 2);
  EXPECT_NEAR(c[1].ratio_geomean, 0.5, 1e-12);
  EXPECT_NEAR(c[1].ratio_low, 0.5, 1e-12);  // the same ratio twice: no spread
  EXPECT_NEAR(c[1].ratio_high, 0.5, 1e-12);
  EXPECT_EQ(c[1].lower, 2);
  EXPECT_EQ(c[3].key, "m");
  EXPECT_EQ(c[3].baseline, "x");
  EXPECT_NEAR(c[3].ratio_geomean, 2.0, 1e-12);
  EXPECT_EQ(c[3].lower, 0);
}

TEST(SweepCompare, NothingSweptOrOutcomesNotTheGridsGiveNothing) {
  SweepGrid grid;
  grid.runs.push_back(GridRun("a.yaml", 1, {{"c", "7"}}));
  EXPECT_TRUE(CompareSweptValues(grid, {Finished(0.1)}).empty());
  const TwoScenarios t;
  EXPECT_TRUE(CompareSweptValues(t.grid, {Finished(0.1)}).empty());
}

TEST(SweepCompare, CsvAndText) {
  const TwoScenarios t;
  const std::vector<PairedComparison> c = CompareSweptValues(t.grid, t.outcomes);
  const std::string csv = ComparisonCsv(c);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "key,baseline,value,scenario,pairs,unpaired,ate_baseline_mean_m,ate_mean_m,lower,"
            "ratio_geomean,ratio_low_2se,ratio_high_2se,passed_baseline,passed,precision_pairs,"
            "map_precision_2_baseline_mean,map_precision_2_mean");
  EXPECT_NE(csv.find("\nk,base,new,a.yaml,2,0,0.150000,0.225000,1,1.0000,0.2500,4.0000,2,1,1,"
                     "0.9000,0.9500\n"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("\nk,base,new,b.yaml,1,1,0.100000,0.100000,0,1.0000,,,1,1,0,,\n"),
            std::string::npos)
      << csv;
  const std::string text = ComparisonText(c);
  EXPECT_EQ(text,
            "k=new against base (paired by scenario, seed and the other swept values; ATE "
            "mean m, lower on, geometric mean of the per-run ratios with 2 SE):\n"
            "  all: 0.133 -> 0.183, 1 / 3, 1.000 (0.449-2.226), passed 3 -> 2, 1 unpaired\n"
            "  a.yaml: 0.150 -> 0.225, 1 / 2, 1.000 (0.250-4.000), passed 2 -> 1\n"
            "  b.yaml: 0.100 -> 0.100, 0 / 1, 1.000, passed 1 -> 1, 1 unpaired\n");
}

TEST(SweepCompare, IndexHtmlShowsTheComparisonOnlyWhenValuesAreSwept) {
  const TwoScenarios t;
  const std::string html =
      SweepIndexHtml(t.grid, t.outcomes, CompareSweptValues(t.grid, t.outcomes));
  EXPECT_NE(html.find("<h2>Each swept value against the first, run by run</h2>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr class=\"all\"><td class=\"t\">k</td><td class=\"t\">new</td>"
                      "<td class=\"t\">base</td><td class=\"t\">all</td><td>3</td>"
                      "<td>0.133 &rarr; 0.183</td><td>1</td><td>1.000</td><td>0.449-2.226</td>"),
            std::string::npos)
      << html;
  SweepGrid single;
  single.runs.push_back(GridRun("a.yaml", 1, {}));
  const std::vector<RunOutcome> one = {Finished(0.1)};
  EXPECT_EQ(SweepIndexHtml(single, one, CompareSweptValues(single, one)).find("<h2>"),
            std::string::npos);
}

}  // namespace
}  // namespace testbed::cli
