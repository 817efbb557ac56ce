#include "hal/options_text.hpp"

#include <map>
#include <set>
#include <type_traits>

#include "hal/text_number.hpp"
#include "slam/rbpf_options_fields.hpp"

namespace testbed::hal {
namespace {

bool ParseValue(const std::string& text, int* out) { return ParseInt32(text, out); }
bool ParseValue(const std::string& text, double* out) { return ParseFiniteDouble(text, out); }
bool ParseValue(const std::string& text, bool* out) { return ParseBool(text, out); }
const char* TypeName(int*) { return "an integer"; }
const char* TypeName(double*) { return "a number"; }
const char* TypeName(bool*) { return "true or false"; }

}  // namespace

bool SetRbpfOption(const std::string& key, const std::string& value, slam::RbpfOptions* options,
                   std::string* error) {
  bool found = false, parsed = false;
  const char* expected = "";
  slam::VisitRbpfOptions(*options, [&](const char* name, auto& field) {
    if (found || key != name) return;
    found = true;
    std::remove_reference_t<decltype(field)> v{};
    expected = TypeName(&v);
    parsed = ParseValue(value, &v);
    if (parsed) field = v;
  });
  if (!found) {
    *error = "unknown SLAM option '" + key + "'";
    return false;
  }
  if (!parsed) {
    *error = "SLAM option '" + key + "' expects " + expected + ", got '" + value + "'";
    return false;
  }
  return true;
}

std::string CanonicalRbpfOptionName(const std::string& key) {
  slam::RbpfOptions probe;
  const void* field = nullptr;
  slam::VisitRbpfOptions(probe, [&](const char* name, auto& f) {
    if (!field && key == name) field = &f;
  });
  std::string canonical;
  slam::VisitRbpfOptions(probe, [&](const char* name, auto& f) {
    if (canonical.empty() && field == &f) canonical = name;  // the first name is the option's own
  });
  return canonical;
}

bool CheckNoAliasConflict(const std::vector<std::string>& keys, std::string* error,
                          std::size_t* second) {
  std::map<std::string, std::string> by_option;  // canonical name -> the key that set it
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string& key = keys[i];
    const std::string option = CanonicalRbpfOptionName(key);
    if (option.empty()) continue;
    const auto [it, fresh] = by_option.emplace(option, key);
    if (!fresh && it->second != key) {
      *error = "keys '" + it->second + "' and '" + key + "' set the same option '" + option + "'";
      if (second) *second = i;
      return false;
    }
  }
  return true;
}

bool ApplyRbpfOptionAssignments(const std::vector<std::string>& assignments,
                                const std::string& origin, slam::RbpfOptions* options,
                                std::string* error) {
  std::set<std::string> seen;  // a repeated key is an error before anything is applied
  for (const std::string& a : assignments) {
    if (!seen.insert(a.substr(0, a.find('='))).second) {
      *error = origin + " '" + a + "': key '" + a.substr(0, a.find('=')) + "' given twice";
      return false;
    }
  }
  if (!CheckNoAliasConflict(std::vector<std::string>(seen.begin(), seen.end()), error)) {
    *error = origin + ": " + *error;
    return false;
  }
  for (const std::string& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0) {
      *error = origin + " '" + a + "': expected key=value";
      return false;
    }
    if (!SetRbpfOption(a.substr(0, eq), a.substr(eq + 1), options, error)) {
      *error = origin + " '" + a + "': " + *error;
      return false;
    }
  }
  return true;
}

bool ValidateRbpfOptions(const slam::RbpfOptions& options, std::string* error) {
  // The filter owns the rules (slam/rbpf_options.hpp); this only turns them into an error message.
  const std::string problem = slam::RbpfOptionsError(options);
  if (problem.empty()) return true;
  *error = "SLAM option " + problem;
  return false;
}

std::vector<std::string> RbpfOptionKeys() {
  std::vector<std::string> keys;
  slam::RbpfOptions o;
  slam::VisitRbpfOptions(o, [&](const char* name, auto&) { keys.emplace_back(name); });
  return keys;
}

}  // namespace testbed::hal
