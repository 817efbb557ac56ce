// Strict reading of YAML mappings for the simulation's config files: every key must be known, every
// value must parse; errors name the file, the line and the key. Internal to sim/.
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

namespace testbed::sim {

/// Reads the fields of one YAML mapping. Construct, call the typed getters for the known keys, then
/// Finish() to reject the keys nobody asked for. The first error sticks.
class YamlFields {
 public:
  /// `where` prefixes messages, e.g. "scenarios/x.yaml" or "scenarios/x.yaml: route".
  YamlFields(const YAML::Node& node, std::string file, std::string where);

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

  /// Fails on any key not asked for by a getter (reported before a missing required key: a
  /// misspelt key is the likelier cause).
  bool Finish();
  /// Records an error about `key` (for checks the getters can't do).
  void Fail(const std::string& key, const std::string& what);

 private:
  YAML::Node Get(const std::string& key, bool required);
  std::string At(const YAML::Node& node) const;

  YAML::Node node_;
  std::string file_, where_, error_;
  std::string missing_;  // first missing required key
  std::set<std::string> asked_;
};

/// "file:line: " for a node (line is 1-based).
std::string YamlLocation(const std::string& file, const YAML::Node& node);

/// Loads a YAML file; false with *error (file and parser message, with line) on failure.
bool LoadYamlFile(const std::string& path, YAML::Node* out, std::string* error);

}  // namespace testbed::sim
