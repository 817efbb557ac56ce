// PLACEHOLDER: replaced by the issue that implements `testbed map`.
#include <cstdio>

#include "tools/testbed/commands.hpp"

int testbed::cli::RunMap(int, char**) {
  std::fputs("testbed map: not implemented yet\n", stderr);
  return 1;
}
