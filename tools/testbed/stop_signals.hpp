// Ctrl-C and SIGTERM end a long run (`testbed map`, `testbed record`) cleanly, outputs still
// written: the signals are blocked in every thread and polled between frames, so no handler and no
// global flag.
#pragma once

namespace testbed::cli {

/// Blocks SIGINT and SIGTERM in the calling thread; call before any device thread starts, so that
/// every thread inherits the mask.
void BlockStopSignals();

/// True once SIGINT or SIGTERM is pending.
bool StopRequested();

}  // namespace testbed::cli
