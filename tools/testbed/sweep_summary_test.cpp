// Collecting a sweep from fake run folders (metrics.json, exit_code, report.png written here):
// statuses, a missing run, summary.csv's exact text, timing.csv, index.html.
#include "tools/testbed/sweep_summary.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tools/testbed/sweep_compare.hpp"
#include "tools/testbed/sweep_html.hpp"
#include "tools/testbed/sweep_jobs.hpp"

namespace testbed::cli {
namespace {

std::string Read(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A sweep folder: 5 runs (passed, expectation failed, error, missing, exit 0 without
// metrics.json) of one scenario over `particles`.
struct FakeSweep {
  std::string dir;
  SweepGrid grid;
};

void Put(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << text;
}

FakeSweep MakeFakeSweep(const std::string& name) {
  FakeSweep f;
  f.dir = ::testing::TempDir() + "/sweep_summary_" + name;
  std::filesystem::remove_all(f.dir);
  f.grid.name = "fake <sweep>";
  f.grid.threads = 1;
  f.grid.swept_keys = {"particles"};
  f.grid.constants = {{"scan.beams", "90"}};
  for (int i = 0; i < 5; ++i) {
    const std::string p = std::to_string(10 * (i + 1));
    f.grid.runs.push_back(SweepRun{"loop__seed1__particles=" + p,
                                   "../scenarios/loop.yaml",
                                   "/s/loop.yaml",
                                   1,
                                   {{"particles", p}, {"scan.beams", "90"}}});
  }
  const auto run = [&f](int i) { return RunFolder(f.dir, f.grid.runs[i]); };
  Put(run(0) + "/metrics.json",
      "{\n  \"scenario\": \"/s/loop.yaml\",\n  \"seed\": 1,\n  \"ate_rmse_m\": 0.0412,\n"
      "  \"odometry_ate_rmse_m\": 0.31,\n  \"final_error_m\": 0.05,\n  \"sensor_seconds\": 90.5,\n"
      "  \"wall_seconds\": 8.25,\n  \"real_time_factor\": 10.97,\n  \"map_precision_1\": 0.9,\n"
      "  \"map_precision_2\": 0.95,\n  \"map_recall_1\": 0.8,\n  \"map_recall_2\": 0.85,\n"
      "  \"map_free_agreement\": 0.99,\n  \"map_occupied_beyond_0.5m\": 3,\n"
      "  \"ended\": \"end of stream\",\n"
      "  \"expectations\": {\"ate_rmse_max_m\": {\"value\": 0.0412, \"limit\": 0.1, \"pass\": "
      "true}},\n  \"passed\": true\n}\n");
  Put(run(0) + "/exit_code", "0\n");
  Put(run(0) + "/report.png", "not really a png");
  Put(run(1) + "/metrics.json",
      "{\"ate_rmse_m\": 0.25, \"wall_seconds\": 7, \"ended\": \"end of stream\", \"passed\": "
      "false,\n \"expectations\": {\"ate_rmse_max_m\": {\"value\": 0.25, \"limit\": 0.1, \"pass\": "
      "false}, \"map_recall_min\": {\"value\": null, \"limit\": 0.8, \"pass\": false},\n"
      " \"final_error_max_m\": {\"value\": 0.01, \"limit\": 0.2, \"pass\": true}}}\n");
  Put(run(1) + "/exit_code", "3\n");
  Put(run(2) + "/metrics.json", "{\"ended\": \"error, with a comma\", \"passed\": false}\n");
  Put(run(2) + "/exit_code", "1\n");
  // run 3: never ran (missing).
  Put(run(4) + "/exit_code", "0\n");  // exit 0 but no metrics.json: an error
  return f;
}

TEST(SweepSummary, StatusesFromExitCodeAndMetrics) {
  const FakeSweep f = MakeFakeSweep("status");
  const std::vector<RunOutcome> o = CollectRuns(f.dir, f.grid);
  ASSERT_EQ(o.size(), 5u);
  EXPECT_EQ(o[0].status, RunStatus::kPassed);
  EXPECT_TRUE(o[0].has_report);
  EXPECT_EQ(o[0].metrics.at("ate_rmse_m"), "0.0412");
  EXPECT_EQ(o[1].status, RunStatus::kExpectationFailed);
  EXPECT_EQ(FailedExpectations(o[1]), "ate_rmse_max_m map_recall_min");
  EXPECT_FALSE(o[1].has_report);
  EXPECT_EQ(o[2].status, RunStatus::kError);
  EXPECT_EQ(o[2].exit_code, "1");
  EXPECT_EQ(o[3].status, RunStatus::kMissing);
  EXPECT_EQ(o[3].exit_code, "");
  EXPECT_EQ(o[4].status, RunStatus::kError);
  EXPECT_EQ(o[4].note, "no metrics.json");
  const SweepTally t = Tally(o);
  EXPECT_EQ(TallyText(t), "5 runs: 1 passed, 1 expectation failed, 2 errors, 1 missing");
  EXPECT_EQ(SweepExitCode(t), 1);
  EXPECT_EQ(SweepExitCode(SweepTally{2, 1, 1, 0, 0}), 3);
  EXPECT_EQ(SweepExitCode(SweepTally{2, 2, 0, 0, 0}), 0);
}

TEST(SweepSummary, StatusWithoutExitCodeComesFromMetrics) {
  const std::string dir = ::testing::TempDir() + "/sweep_summary_no_code";
  std::filesystem::remove_all(dir);
  Put(dir + "/a/metrics.json", "{\"passed\": true, \"ended\": \"duration\"}");
  Put(dir + "/b/metrics.json", "{\"passed\": false, \"ended\": \"duration\"}");
  Put(dir + "/c/metrics.json", "{\"passed\": false, \"ended\": \"error\"}");
  Put(dir + "/d/metrics.json", "{\"passed\": tru");
  EXPECT_EQ(CollectRun(dir + "/a").status, RunStatus::kPassed);
  EXPECT_EQ(CollectRun(dir + "/b").status, RunStatus::kExpectationFailed);
  EXPECT_EQ(CollectRun(dir + "/c").status, RunStatus::kError);
  Put(dir + "/e/metrics.json", "{\"passed\": true, \"ended\": \"interrupted\"}");
  Put(dir + "/f/metrics.json", "{\"passed\": true, \"ended\": \"interrupted\"}");
  Put(dir + "/f/exit_code", "0\n");
  EXPECT_EQ(CollectRun(dir + "/e").status, RunStatus::kError);
  EXPECT_EQ(CollectRun(dir + "/f").status, RunStatus::kError);  // Ctrl-C: figures of a part
  EXPECT_EQ(CollectRun(dir + "/f").note, "interrupted");
  const RunOutcome d = CollectRun(dir + "/d");
  EXPECT_EQ(d.status, RunStatus::kError);
  EXPECT_NE(d.note.find("not valid YAML"), std::string::npos) << d.note;
}

TEST(SweepSummary, CsvHasOneRowPerRunInGridOrder) {
  const FakeSweep f = MakeFakeSweep("csv");
  const std::vector<RunOutcome> o = CollectRuns(f.dir, f.grid);
  const std::string header =
      "name,scenario,seed,particles,status,exit_code,ate_rmse_m,odometry_ate_rmse_m,"
      "final_error_m,sensor_seconds,map_precision_1,map_precision_2,map_recall_1,map_recall_2,"
      "map_free_agreement,map_occupied_beyond_0.5m,ended,passed,failed_expectations\n";
  EXPECT_EQ(SummaryCsv(f.grid, o),
            header +
                "loop__seed1__particles=10,../scenarios/loop.yaml,1,10,passed,0,0.0412,0.31,0.05,"
                "90.5,0.9,0.95,0.8,0.85,0.99,3,end of stream,true,\n"
                "loop__seed1__particles=20,../scenarios/loop.yaml,1,20,expectation failed,3,0.25,"
                ",,,,,,,,,end of stream,false,ate_rmse_max_m map_recall_min\n"
                "loop__seed1__particles=30,../scenarios/loop.yaml,1,30,error,1,,,,,,,,,,,"
                "\"error, with a comma\",false,\n"
                "loop__seed1__particles=40,../scenarios/loop.yaml,1,40,missing,,,,,,,,,,,,,,\n"
                "loop__seed1__particles=50,../scenarios/loop.yaml,1,50,error,0,,,,,,,,,,,,,\n");
  EXPECT_EQ(TimingCsv(f.grid, o),
            "name,status,wall_seconds,real_time_factor,update_ms_mean,update_ms_p95,peak_rss_mb\n"
            "loop__seed1__particles=10,passed,8.25,10.97,,,\n"
            "loop__seed1__particles=20,expectation failed,7,,,,\n"
            "loop__seed1__particles=30,error,,,,,\n"
            "loop__seed1__particles=40,missing,,,,,\n"
            "loop__seed1__particles=50,error,,,,,\n");
}

TEST(SweepSummary, HtmlTableLinksReportsAndLogsAndMarksFailures) {
  const FakeSweep f = MakeFakeSweep("html");
  const std::vector<RunOutcome> o = CollectRuns(f.dir, f.grid);
  std::string error;
  const std::vector<PairedComparison> comparisons = CompareSweptValues(f.grid, o);
  ASSERT_TRUE(WriteSweepSummary(f.dir, f.grid, o, comparisons, &error)) << error;
  const std::string html = Read(f.dir + "/index.html");
  EXPECT_EQ(html, SweepIndexHtml(f.grid, o, comparisons));
  EXPECT_EQ(Read(f.dir + "/summary.csv"), SummaryCsv(f.grid, o));
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<title>sweep fake &lt;sweep&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("<b>5 runs</b><b>1 passed</b><b class=\"bad\">1 expectation failed</b>"
                      "<b class=\"bad\">2 errors</b><b class=\"bad\">1 missing</b>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<code>scan.beams=90</code>"), std::string::npos);
  EXPECT_NE(html.find("<img src=\"runs/loop__seed1__particles=10/report.png\""), std::string::npos);
  EXPECT_EQ(html.find("particles=20/report.png"), std::string::npos);  // it has none
  EXPECT_NE(html.find("<a href=\"runs/loop__seed1__particles=20/log.txt\">log</a>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr class=\"passed\">"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"expectation\">"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"error\">"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"missing\">"), std::string::npos);
  EXPECT_NE(html.find("ate_rmse_max_m: 0.25 (limit 0.1)<br>map_recall_min: none (limit 0.8)"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<td>0.0412</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>10.97</td>"), std::string::npos);  // the real-time factor
  EXPECT_EQ(html.substr(html.size() - 16), "</body>\n</html>\n");
  EXPECT_EQ(HtmlEscape("a&<>\"'"), "a&amp;&lt;&gt;&quot;&#39;");
}

}  // namespace
}  // namespace testbed::cli
