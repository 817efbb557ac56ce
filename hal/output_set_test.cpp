// OutputSet: staged files appear only at Commit, the commit file last; an abandoned set leaves the
// previous outputs (less their commit file); stale staging folders of dead processes are removed.
#include "hal/output_set.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace testbed::hal {
namespace {

namespace fs = std::filesystem;

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "output_set_" + name;
  fs::remove_all(dir);
  return dir;
}

TEST(OutputSet, FilesAppearAtCommitWithTheCommitFileLast) {
  const std::string dir = FreshDir("commit");
  std::string error;
  auto set = OutputSet::Begin(dir, "metrics.json", 1 << 16, &error);
  ASSERT_TRUE(set) << error;
  ASSERT_TRUE(set->Add("metrics.json", "{}\n", &error)) << error;
  ASSERT_TRUE(set->Add("map.pgm", "P5", &error)) << error;
  EXPECT_FALSE(fs::exists(dir + "/map.pgm"));  // staged only
  EXPECT_TRUE(fs::exists(set->staging() + "/map.pgm"));
  ASSERT_TRUE(set->Commit(&error)) << error;
  EXPECT_EQ(Read(dir + "/map.pgm"), "P5");
  EXPECT_EQ(Read(dir + "/metrics.json"), "{}\n");
  const std::string staging = set->staging();
  set.reset();
  EXPECT_FALSE(fs::exists(staging));
}

TEST(OutputSet, AnAbandonedSetKeepsTheOldFilesButNotTheirCommitFile) {
  const std::string dir = FreshDir("abandon");
  std::string error;
  {
    auto first = OutputSet::Begin(dir, "metrics.json", 0, &error);
    ASSERT_TRUE(first && first->Add("map.pgm", "old", &error) &&
                first->Add("metrics.json", "old", &error) && first->Commit(&error))
        << error;
  }
  {
    auto second = OutputSet::Begin(dir, "metrics.json", 0, &error);
    ASSERT_TRUE(second) << error;
    // The previous run's metrics.json is gone from the start: it no longer vouches for map.pgm.
    EXPECT_FALSE(fs::exists(dir + "/metrics.json"));
    ASSERT_TRUE(second->Add("map.pgm", "new", &error)) << error;
  }  // destroyed uncommitted (the run crashed or could not write everything)
  EXPECT_EQ(Read(dir + "/map.pgm"), "old");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.is_directory();
  EXPECT_EQ(entries, 0);  // no staging folder left
}

TEST(OutputSet, StaleStagingFoldersOfDeadProcessesAreRemoved) {
  const std::string dir = FreshDir("stale");
  fs::create_directories(dir + "/.partial-999999999-0");  // no such process
  fs::create_directories(dir + "/.partial-1-0");          // init is alive: not ours to remove
  std::ofstream(dir + "/.partial-999999999-0/map.pgm") << "x";
  std::string error;
  auto set = OutputSet::Begin(dir, "metrics.json", 0, &error);
  ASSERT_TRUE(set) << error;
  EXPECT_FALSE(fs::exists(dir + "/.partial-999999999-0"));
  EXPECT_TRUE(fs::exists(dir + "/.partial-1-0"));
}

TEST(OutputSet, AProbeLargerThanTheFileSizeLimitIsReportedAsAFullDisk) {
  // RLIMIT_FSIZE stands in for a full disk: writes beyond it fail (SIGXFSZ ignored: EFBIG).
  const std::string dir = FreshDir("full");
  rlimit old{};
  getrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 1 << 20;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string error;
  auto set = OutputSet::Begin(dir, "metrics.json", 4 << 20, &error);
  setrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, SIG_DFL);
  EXPECT_FALSE(set);
  EXPECT_NE(error.find(dir + ": cannot write 4 MB of outputs there"), std::string::npos) << error;
  EXPECT_NE(error.find("is the disk full?"), std::string::npos) << error;
}

}  // namespace
}  // namespace testbed::hal
