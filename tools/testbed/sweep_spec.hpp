// `testbed sweep`'s spec file (SPEC.yaml: scenarios x seeds x option values) and its expansion into
// the grid of runs, each with a deterministic folder name. Parsing is strict: unknown and
// duplicate keys, empty lists and repeated values are errors naming the file, the line and the key.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace testbed::cli {

/// One `set:` key and its values in file order (one value: a constant, two or more: swept).
struct SweepOption {
  std::string key;
  std::vector<std::string> values;
};

/// A parsed SPEC.yaml.
struct SweepSpec {
  std::string name;                         ///< `name`, else the spec file's stem
  std::vector<std::string> scenarios;       ///< as written in the spec
  std::vector<std::string> scenario_paths;  ///< absolute, resolved against the spec's folder
  std::vector<unsigned long long> seeds;    ///< `seeds: [..]` or `seeds: {from: a, to: b}`
  std::string robot;                        ///< absolute; empty: `testbed run`'s default
  int threads = 1;                          ///< `--threads` of every run
  std::string duration;                     ///< `--duration` of every run as written; "": none
  std::vector<SweepOption> set;             ///< file order
};

/// One run of the grid.
struct SweepRun {
  std::string name;           ///< its folder under DIR/runs/
  std::string scenario;       ///< as written in the spec
  std::string scenario_path;  ///< absolute
  unsigned long long seed = 0;
  std::vector<std::pair<std::string, std::string>> set;  ///< every `set:` key (file order)
};

/// The expanded sweep: what the runner, the emitters and `--collect` work from.
struct SweepGrid {
  std::string name;
  std::string robot;  ///< absolute; empty: `testbed run`'s default
  int threads = 1;
  std::string duration;                 ///< `--duration` of every run; empty: the whole scenario
  std::vector<std::string> swept_keys;  ///< keys with 2+ values
  std::vector<std::pair<std::string, std::string>> constants;  ///< keys with one value
  std::vector<SweepRun> runs;                                  ///< in the grid's order
};

/// Parses SPEC.yaml. False with *error ("file:line: key 'k': what", or a YAML syntax error).
bool LoadSweepSpec(const std::string& path, SweepSpec* spec, std::string* error);

/// The cartesian product scenarios x seeds x swept values: scenario outermost, then seed, then
/// the swept keys in file order (the last varying fastest). Names are
/// `<scenario stem>__seed<S>[__<key>=<value>...]` over the swept keys, characters outside
/// [A-Za-z0-9._=+-] replaced by '_', names longer than 120 characters shortened with a hash;
/// names that still collide (two scenarios with one stem) get `__<index in the grid>`.
SweepGrid ExpandSweep(const SweepSpec& spec);

/// `text` with every character outside [A-Za-z0-9._=+-] replaced by '_' (and "" -> "_").
std::string SanitizeName(const std::string& text);

}  // namespace testbed::cli
