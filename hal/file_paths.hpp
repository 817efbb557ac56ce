// Paths written inside config files (robot files, scenarios, sweep specs) are relative to the
// file's own folder. One pair of functions for every reader.
#pragma once

#include <string>

namespace testbed::hal {

/// The folder of the file `path`: "" for a bare name (the working directory, spelled so that
/// ResolvePath leaves a relative path unchanged), "/" for a file in the root, else the part
/// before the last '/'.
inline std::string ParentDirectory(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return "";
  return slash == 0 ? "/" : path.substr(0, slash);
}

/// `path` resolved against the folder `base_dir`: unchanged when empty, absolute, or when
/// `base_dir` is "" (the working directory).
inline std::string ResolvePath(const std::string& base_dir, const std::string& path) {
  if (path.empty() || path[0] == '/' || base_dir.empty()) return path;
  return base_dir.back() == '/' ? base_dir + path : base_dir + "/" + path;
}

}  // namespace testbed::hal
