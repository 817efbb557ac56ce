// PLACEHOLDER: replaced by the issue that implements `testbed render`.
#include <cstdio>

#include "tools/testbed/commands.hpp"

int testbed::cli::RunRender(int, char**) {
  std::fputs("testbed render: not implemented yet\n", stderr);
  return 1;
}
