// Writing output files atomically: the contents go to a temporary file in the destination's folder,
// which is then renamed into place, so a reader never sees a half-written file.
#pragma once

#include <string>

namespace testbed::hal {

/// Writes `contents` to `path` through a temporary file in the same folder and rename(2).
/// Returns false with `*error` = "PATH: what went wrong" when the folder is missing or not
/// writable.
bool WriteFileAtomically(const std::string& path, const std::string& contents, std::string* error);

/// Creates `path` and its missing parents (like `mkdir -p`). Returns false with `*error` on
/// failure.
bool MakeDirectories(const std::string& path, std::string* error);

}  // namespace testbed::hal
