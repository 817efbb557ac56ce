// Shared by the CLI tests: run build/bin/testbed (TESTBED_CLI, set by tests/CMakeLists.txt) and
// read files it wrote.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace testbed::testing {

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

/// Runs `testbed ARGUMENTS` through the shell; exit code 128 + signal when it was killed.
inline Result RunTestbed(const std::string& arguments) {
  Result r;
  const std::string command = std::string(TESTBED_CLI) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    r.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

/// An empty folder `name` under the test temporary directory (removed first if it exists), as a
/// normalised path: the commands normalise theirs, so the tests compare like with like.
inline std::string FreshDir(const std::string& name) {
  const std::string dir =
      (std::filesystem::path(::testing::TempDir()) / name).lexically_normal().string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace testbed::testing
