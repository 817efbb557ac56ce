// The one strict reader of the project's YAML files (robot files, their `sim:` sections, scenarios,
// simulation profiles, sweep specs): every key must be known, none may be given twice, every value
// must parse with one grammar (hal/text_number.hpp: numbers, integers, true/false/1/0), and every
// error names the file, the line and the key's full path, in the form of hal::ConfigEntry::Where():
//
//   scenarios/x.yaml:12: key 'route.speed': expected a number, got 'fast'
//
// Mappings are read with YamlFields; robot files, whose sections the backends read as flat keys,
// are flattened into hal::ConfigEntry values by FlattenYaml. yaml-cpp appears in this header only:
// include it from .cpp files.
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "hal/config_entry.hpp"

namespace testbed::config {

/// Parses YAML text; false with "FILE:LINE: not valid YAML: what" on a syntax error.
bool ParseYaml(const std::string& text, const std::string& file, YAML::Node* out,
               std::string* error);

/// Reads and parses the file at `path`, refusing one over `max_bytes` (a config file is a few kB;
/// yaml-cpp takes about 100x a file's size in memory). `what` names the kind of file in messages
/// ("robot file", "scenario").
bool LoadYamlFile(const std::string& path, const std::string& what, YAML::Node* out,
                  std::string* error, std::uintmax_t max_bytes = 1 << 20);

/// `key` joined to `path` with a dot ("route" + "speed": "route.speed"; "" + "seed": "seed").
std::string JoinKey(const std::string& path, const std::string& key);

/// The key path of item `i` of the list at `path` ("faults" + 2: "faults[2]").
std::string ItemKey(const std::string& path, std::size_t i);

/// The entry of `node` (a scalar: its text) under the full key `key` of `file`. A node without a
/// mark (one a `--set` override created) gets origin "--set" and line 0.
hal::ConfigEntry EntryOf(const std::string& file, const std::string& key, const YAML::Node& node);

/// Reads the fields of one YAML mapping, the one at key path `path` of `file` ("" for the file's
/// root; "sim.camera"; "faults[2]" for an item of a list). Construct, call the typed getters for
/// the known keys, then Finish() to reject the keys nobody asked for. The first error sticks.
class YamlFields {
 public:
  YamlFields(const YAML::Node& node, std::string file, std::string path);

  bool ok() const { return error_.empty() && missing_.empty(); }
  const std::string& error() const { return error_.empty() ? missing_ : error_; }
  bool Has(const std::string& key) const;

  /// Each getter leaves *out unchanged when the key is absent (or fails if `required`).
  void Double(const std::string& key, double* out, bool required = false);
  void PositiveDouble(const std::string& key, double* out, bool required = false);
  void NonNegativeDouble(const std::string& key, double* out, bool required = false);
  void Int(const std::string& key, int* out, bool required = false);
  void Uint64(const std::string& key, unsigned long long* out, bool required = false);
  void Bool(const std::string& key, bool* out, bool required = false);
  void String(const std::string& key, std::string* out, bool required = false);
  /// A sub-node (mapping or sequence) the caller reads itself; an undefined (false) node when
  /// absent.
  YAML::Node Node(const std::string& key, bool required = false);
  /// The full key path of `key` here, for a sub-node's reader ("route" + "waypoints").
  std::string PathOf(const std::string& key) const { return JoinKey(path_, key); }

  /// Fails on any key not asked for by a getter, naming the keys that are (reported before a
  /// missing required key: a misspelt key is the likelier cause).
  bool Finish();
  /// Records an error about `key` (for checks the getters can't do); at the mapping itself when
  /// `key` is absent.
  void Fail(const std::string& key, const std::string& what);

 private:
  YAML::Node Get(const std::string& key, bool required);
  YAML::Node KeyNode(const std::string& key) const;
  hal::ConfigEntry Entry(const std::string& key, const YAML::Node& node) const;

  YAML::Node node_;
  std::string file_, path_, error_;
  std::string missing_;  // first missing required key
  std::set<std::string> asked_;
  std::vector<std::string> asked_order_;  // for the unknown-key message
};

/// "FILE:LINE: key 'PATH'" of a mapping or value (hal::ConfigEntry::Where()), for checks made after
/// reading: "FILE:LINE: key 'sim.camera.noise': min_range_m must be below max_range_m".
std::string WhereOf(const std::string& file, const std::string& path, const YAML::Node& node);

/// Flattens the nested mappings of `map` into one entry per scalar under its dotted key (`prefix`
/// first), relative paths anchored at `base_dir`. A key given twice, a list or an empty value is an
/// error; the keys of `kept` (full paths) must be mappings and are entered once with value
/// "<section>", for a reader of their own.
bool FlattenYaml(const YAML::Node& map, const std::string& prefix, const std::string& file,
                 const std::string& base_dir, const std::set<std::string>& kept,
                 std::vector<hal::ConfigEntry>* entries, std::string* error);

}  // namespace testbed::config
