// PLACEHOLDER: replaced by the issue that implements `testbed replay`.
#include <cstdio>

#include "tools/testbed/commands.hpp"

int testbed::cli::RunReplay(int, char**) {
  std::fputs("testbed replay: not implemented yet\n", stderr);
  return 1;
}
