// PLACEHOLDER: replaced by the issue that implements `testbed record`.
#include <cstdio>

#include "tools/testbed/commands.hpp"

int testbed::cli::RunRecord(int, char**) {
  std::fputs("testbed record: not implemented yet\n", stderr);
  return 1;
}
