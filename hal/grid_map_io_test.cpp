#include "hal/grid_map_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace testbed::hal {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A 3 x 2 grid: row 0 (bottom) = occupied, free, unknown; row 1 (top) = in between, 0.65, 0.196.
slam::ProbabilityGrid TinyGrid() {
  slam::ProbabilityGrid g;
  g.resolution = 0.05;
  g.origin_x = -1.25;
  g.origin_y = 2.5;
  g.width = 3;
  g.height = 2;
  g.probability = {0.9f, 0.1f, -1.0f, 0.5f, 0.65f, 0.196f};
  return g;
}

TEST(GridMapIo, PgmRowsAreFlippedAndTrinary) {
  const std::string pgm = FormatPgm(TinyGrid());
  const std::string header_end = "\n3 2\n255\n";
  const auto at = pgm.find(header_end);
  ASSERT_EQ(pgm.rfind("P5\n", 0), 0u);
  ASSERT_NE(at, std::string::npos);
  const std::string pixels = pgm.substr(at + header_end.size());
  ASSERT_EQ(pixels.size(), 6u);
  // First image row is the top of the map (grid row 1): 205 (0.5), 0 (0.65), 254 (0.196).
  const unsigned char expected[] = {205, 0, 254, 0, 254, 205};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(static_cast<unsigned char>(pixels[i]), expected[i]) << i;
}

TEST(GridMapIo, WritesMapServerYamlBesideTheImage) {
  const std::string dir = ::testing::TempDir() + "/grid_map_io_test";
  std::filesystem::create_directories(dir);
  std::string error;
  ASSERT_TRUE(WriteGridMap(dir + "/map.pgm", dir + "/map.yaml", TinyGrid(), &error)) << error;
  EXPECT_EQ(ReadAll(dir + "/map.yaml"),
            "image: map.pgm\nresolution: 0.05\norigin: [-1.25, 2.5, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_EQ(ReadAll(dir + "/map.pgm"), FormatPgm(TinyGrid()));
  // No temporary file left behind.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    files += entry.is_regular_file();
  EXPECT_EQ(files, 2);
  std::filesystem::remove_all(dir);
}

TEST(GridMapIo, RefusesBadGridsAndMissingFolders) {
  std::string error;
  slam::ProbabilityGrid bad = TinyGrid();
  bad.probability.pop_back();
  EXPECT_FALSE(WriteGridMap("/tmp/x.pgm", "/tmp/x.yaml", bad, &error));
  EXPECT_NE(error.find("5 cells for 3 x 2"), std::string::npos) << error;
  EXPECT_FALSE(WriteGridMap("/nonexistent/m.pgm", "/nonexistent/m.yaml", TinyGrid(), &error));
  EXPECT_NE(error.find("/nonexistent/m.pgm"), std::string::npos) << error;
}

TEST(GridMapIo, AnEmptyGridIsWrittenAsOneUnknownCell) {
  const testbed::slam::ProbabilityGrid one = GridOrOneUnknownCell({});
  EXPECT_EQ(one.width, 1);
  EXPECT_EQ(one.height, 1);
  ASSERT_EQ(one.probability.size(), 1u);
  EXPECT_LT(one.probability[0], 0.0f);  // never observed
  testbed::slam::ProbabilityGrid two;
  two.width = 2;
  two.height = 1;
  two.probability = {0.0f, 1.0f};
  EXPECT_EQ(GridOrOneUnknownCell(two).probability, two.probability);
}

}  // namespace
}  // namespace testbed::hal
