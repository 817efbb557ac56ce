// Test helper: absolute paths of committed files. Tests run with the source dir as working
// directory (TESTBED_SOURCE_DIR, set by CTest, overrides it).
#pragma once

#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <string>

namespace testbed::sim {

inline std::string SourcePath(const std::string& relative) {
  const char* root = std::getenv("TESTBED_SOURCE_DIR");
  if (root && *root) return std::string(root) + "/" + relative;
  char cwd[PATH_MAX];
  return getcwd(cwd, sizeof(cwd)) ? std::string(cwd) + "/" + relative : relative;
}

}  // namespace testbed::sim
