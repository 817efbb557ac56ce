// The `testbed` subcommands. Each is `int Run<Name>(int argc, char** argv)` with argv[0] the
// subcommand's name, returning the process exit code; each lives in its own
// tools/testbed/cmd_<name>.cpp.
#pragma once

namespace testbed::cli {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(int argc, char** argv);
};

int RunReplay(int argc, char** argv);
int RunCorrupt(int argc, char** argv);
int RunEval(int argc, char** argv);
int RunConsistency(int argc, char** argv);
int RunMap(int argc, char** argv);
int RunRecord(int argc, char** argv);
int RunKobukiEmulator(int argc, char** argv);
#ifdef TESTBED_HAVE_SIM
int RunRender(int argc, char** argv);
int RunSimulate(int argc, char** argv);
int RunRun(int argc, char** argv);
int RunSweep(int argc, char** argv);
#endif

}  // namespace testbed::cli
