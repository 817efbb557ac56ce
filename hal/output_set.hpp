// A run's output files written as a set, so that a folder never mixes two runs' files and a crash,
// a signal or a full disk never leaves a half-written one behind:
//
//   1. Begin(dir): removes stale staging folders of earlier runs that died (DIR/.partial-PID-* of
//      processes no longer alive), removes the previous run's commit file (metrics.json), creates
//      DIR/.partial-PID-N/ and writes `probe_bytes` there (fsync'd, then deleted), so a full disk
//      is reported before the run, not after it.
//   2. Add(name, bytes): stages a file (written and fsync'd in the staging folder).
//   3. Commit(): renames every staged file into DIR, the commit file last, fsyncs DIR and removes
//   the
//      staging folder. A commit file in DIR therefore always belongs to the files beside it.
// Destroying an uncommitted set removes its staging folder (the previous outputs, but for the
// commit file, stay).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace testbed::hal {

class OutputSet {
 public:
  /// Null with `*error` ("DIR: ...") when DIR cannot be created or written, or the probe fails.
  static std::unique_ptr<OutputSet> Begin(const std::string& dir, const std::string& commit_file,
                                          std::size_t probe_bytes, std::string* error);
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  /// Stages `name` (a file name, no folder) with `contents`. False with `*error` ("DIR/name: ...").
  bool Add(const std::string& name, const std::string& contents, std::string* error);
  /// Moves the staged files into place, the commit file last. False with `*error`; files renamed
  /// before a failure stay, the commit file is then not written.
  bool Commit(std::string* error);

  const std::string& dir() const { return dir_; }
  /// The staging folder (for tests).
  const std::string& staging() const { return staging_; }

 private:
  OutputSet(std::string dir, std::string staging, std::string commit_file);
  std::string dir_, staging_, commit_file_;
  std::vector<std::string> staged_;
  bool committed_ = false;
};

}  // namespace testbed::hal
