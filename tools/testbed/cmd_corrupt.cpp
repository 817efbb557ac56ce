// PLACEHOLDER: replaced by the issue that implements `testbed corrupt`.
#include <cstdio>

#include "tools/testbed/commands.hpp"

int testbed::cli::RunCorrupt(int, char**) {
  std::fputs("testbed corrupt: not implemented yet\n", stderr);
  return 1;
}
