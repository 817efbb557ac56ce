#include "sim/yaml_fields.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "hal/text_number.hpp"

namespace testbed::sim {

std::string YamlLocation(const std::string& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return file + ": ";
  return file + ":" + std::to_string(mark.line + 1) + ": ";
}

bool LoadYamlFile(const std::string& path, YAML::Node* out, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "cannot open '" + path + "': " + std::strerror(errno);
    return false;
  }
  std::stringstream text;
  text << in.rdbuf();
  try {
    *out = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    *error = path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg;
    return false;
  }
  return true;
}

YamlFields::YamlFields(const YAML::Node& node, std::string file, std::string where)
    : node_(node), file_(std::move(file)), where_(std::move(where)) {
  if (!node_.IsMap()) {
    error_ = YamlLocation(file_, node_) + where_ + ": expected a mapping of keys to values";
    return;
  }
  // yaml-cpp keeps a repeated key and answers lookups with the first: which one the author meant
  // is unknown, so it is an error (as in robot files).
  std::set<std::string> keys;
  for (const auto& item : node_) {
    if (item.first.IsScalar() && !keys.insert(item.first.Scalar()).second) {
      error_ = At(item.first) + where_ + ": key '" + item.first.Scalar() + "' given twice";
      return;
    }
  }
}

std::string YamlFields::At(const YAML::Node& node) const { return YamlLocation(file_, node); }

void YamlFields::Fail(const std::string& key, const std::string& what) {
  if (!error_.empty()) return;
  const YAML::Node& map = node_;  // const access: a missing key is not inserted
  const YAML::Node n = map.IsMap() ? map[key] : YAML::Node(YAML::NodeType::Undefined);
  error_ = (n ? At(n) : At(node_)) + where_ + ": key '" + key + "' " + what;
}

bool YamlFields::Has(const std::string& key) const { return node_.IsMap() && node_[key]; }

YAML::Node YamlFields::Get(const std::string& key, bool required) {
  asked_.insert(key);
  if (!ok()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& map = node_;  // const access: a missing key is not inserted
  const YAML::Node n = map[key];
  if (!n && required) {
    if (missing_.empty()) missing_ = At(node_) + where_ + ": missing required key '" + key + "'";
    return YAML::Node(YAML::NodeType::Undefined);
  }
  if (n && n.IsNull()) {
    Fail(key, "has no value");
    return YAML::Node(YAML::NodeType::Undefined);
  }
  return n;
}

void YamlFields::Double(const std::string& key, double* out, bool required) {
  const YAML::Node n = Get(key, required);
  if (!n) return;
  const std::string text = n.IsScalar() ? n.Scalar() : std::string();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(v)) {
    Fail(key, "expects a number, got '" + text + "'");
    return;
  }
  *out = v;
}

void YamlFields::PositiveDouble(const std::string& key, double* out, bool required) {
  double v = *out;
  Double(key, &v, required);
  if (ok() && Has(key) && !(v > 0.0)) Fail(key, "must be positive, got " + node_[key].Scalar());
  if (ok()) *out = v;
}

void YamlFields::NonNegativeDouble(const std::string& key, double* out, bool required) {
  double v = *out;
  Double(key, &v, required);
  if (ok() && Has(key) && !(v >= 0.0))
    Fail(key, "must not be negative, got " + node_[key].Scalar());
  if (ok()) *out = v;
}

void YamlFields::Int(const std::string& key, int* out, bool required) {
  const YAML::Node n = Get(key, required);
  if (!n) return;
  const std::string text = n.IsScalar() ? n.Scalar() : std::string();
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < -2147483647L || v > 2147483647L) {
    Fail(key, "expects an integer, got '" + text + "'");
    return;
  }
  *out = static_cast<int>(v);
}

void YamlFields::Uint64(const std::string& key, unsigned long long* out, bool required) {
  const YAML::Node n = Get(key, required);
  if (!n) return;
  const std::string text = n.IsScalar() ? n.Scalar() : std::string();
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || *end != '\0' || errno != 0) {
    Fail(key, "expects a non-negative integer, got '" + text + "'");
    return;
  }
  *out = v;
}

void YamlFields::Bool(const std::string& key, bool* out, bool required) {
  const YAML::Node n = Get(key, required);
  if (!n) return;
  const std::string text = n.IsScalar() ? n.Scalar() : std::string();
  if (!hal::ParseBool(text, out)) Fail(key, "expects true or false, got '" + text + "'");
}

void YamlFields::String(const std::string& key, std::string* out, bool required) {
  const YAML::Node n = Get(key, required);
  if (!n) return;
  if (!n.IsScalar() || n.Scalar().empty()) {
    Fail(key, "expects a non-empty text value");
    return;
  }
  *out = n.Scalar();
}

YAML::Node YamlFields::Node(const std::string& key, bool required) { return Get(key, required); }

bool YamlFields::Finish() {
  if (!error_.empty()) return false;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (!asked_.count(key)) {
      error_ = At(kv.first) + where_ + ": unknown key '" + key + "'";
      return false;
    }
  }
  return missing_.empty();
}

}  // namespace testbed::sim
