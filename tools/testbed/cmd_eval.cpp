// PLACEHOLDER: replaced by the issue that implements `testbed eval`.
#include <cstdio>

#include "tools/testbed/commands.hpp"

int testbed::cli::RunEval(int, char**) {
  std::fputs("testbed eval: not implemented yet\n", stderr);
  return 1;
}
