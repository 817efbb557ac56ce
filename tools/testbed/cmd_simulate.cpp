// PLACEHOLDER: replaced by the issue that implements `testbed simulate`.
#include <cstdio>

#include "tools/testbed/commands.hpp"

int testbed::cli::RunSimulate(int, char**) {
  std::fputs("testbed simulate: not implemented yet\n", stderr);
  return 1;
}
