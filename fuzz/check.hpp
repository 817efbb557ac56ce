// A fuzz target's property check: a violated property prints which, prefixed by the target's
// name, and aborts, so that libFuzzer keeps the input as a crash.
#pragma once

#include <errno.h>  // program_invocation_short_name (glibc)

#include <cstdio>
#include <cstdlib>

namespace testbed::fuzz {

inline void Check(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "%s: property violated: %s\n", program_invocation_short_name, what);
  std::abort();
}

}  // namespace testbed::fuzz
