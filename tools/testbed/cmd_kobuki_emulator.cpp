// PLACEHOLDER: replaced by the issue that implements `testbed kobuki-emulator`.
#include <cstdio>

#include "tools/testbed/commands.hpp"

int testbed::cli::RunKobukiEmulator(int, char**) {
  std::fputs("testbed kobuki-emulator: not implemented yet\n", stderr);
  return 1;
}
