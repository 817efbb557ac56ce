#include "hal/file_paths.hpp"

#include <gtest/gtest.h>

namespace testbed::hal {
namespace {

TEST(FilePaths, ParentDirectoryOfBareRootedAndNestedNames) {
  EXPECT_EQ(ParentDirectory("robot.yaml"), "");
  EXPECT_EQ(ParentDirectory("/robot.yaml"), "/");
  EXPECT_EQ(ParentDirectory("robots/sim.yaml"), "robots");
  EXPECT_EQ(ParentDirectory("/a/b/c.yaml"), "/a/b");
}

TEST(FilePaths, ResolvePathKeepsAbsoluteAndEmptyAndJoinsOnce) {
  EXPECT_EQ(ResolvePath("robots", "../scenes/x.xml"), "robots/../scenes/x.xml");
  EXPECT_EQ(ResolvePath("", "x.xml"), "x.xml");
  EXPECT_EQ(ResolvePath("/", "x.xml"), "/x.xml");  // a file in the root: not "//x.xml"
  EXPECT_EQ(ResolvePath("robots", "/abs/x.xml"), "/abs/x.xml");
  EXPECT_EQ(ResolvePath("robots", ""), "");
  EXPECT_EQ(ResolvePath(ParentDirectory("/r.yaml"), "s.xml"), "/s.xml");
}

}  // namespace
}  // namespace testbed::hal
