#include "config/yaml_fields.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hal/text_number.hpp"

namespace testbed::config {

bool ParseYaml(const std::string& text, const std::string& file, YAML::Node* out,
               std::string* error) {
  try {
    *out = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    *error = file + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg;
    return false;
  }
  return true;
}

bool LoadYamlFile(const std::string& path, const std::string& what, YAML::Node* out,
                  std::string* error, std::uintmax_t max_bytes) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open the " + what + ": " + std::strerror(errno);
    return false;
  }
  std::error_code ec;
  if (const std::uintmax_t size = std::filesystem::file_size(path, ec); !ec && size > max_bytes) {
    *error = path + ": " + std::to_string(size) + " bytes: larger than a " + what + " can be (" +
             std::to_string(max_bytes >> 20) + " MiB)";
    return false;
  }
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    *error = path + ": cannot read the " + what;
    return false;
  }
  return ParseYaml(text.str(), path, out, error);
}

std::string JoinKey(const std::string& path, const std::string& key) {
  return path.empty() ? key : key.empty() ? path : path + "." + key;
}

std::string ItemKey(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

hal::ConfigEntry EntryOf(const std::string& file, const std::string& key, const YAML::Node& node) {
  hal::ConfigEntry e;
  e.key = key;
  e.value = node.IsScalar() ? node.Scalar() : std::string();
  const int line = node.Mark().line;
  e.origin = line < 0 ? "--set" : file;
  e.line = line < 0 ? 0 : line + 1;
  return e;
}

std::string WhereOf(const std::string& file, const std::string& path, const YAML::Node& node) {
  if (path.empty()) {  // the file's root: no key to name
    const int line = node.Mark().line;
    return line < 0 ? file : file + ":" + std::to_string(line + 1);
  }
  return EntryOf(file, path, node).Where();
}

namespace {

// A value as an error message shows it: the scalar quoted, or "a section".
std::string Shown(const YAML::Node& n) {
  return n.IsScalar() ? "'" + n.Scalar() + "'" : std::string("a section");
}

}  // namespace

YamlFields::YamlFields(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap()) {
    error_ = WhereOf(file_, path_, node_) + ": expected a mapping of keys to values";
    return;
  }
  // yaml-cpp keeps a repeated key and answers lookups with the first: which one the author meant
  // is unknown, so it is an error.
  std::set<std::string> keys;
  for (const auto& item : node_) {
    if (!item.first.IsScalar()) {
      error_ = WhereOf(file_, path_, item.first) + ": expected a key (a plain word)";
      return;
    }
    if (!keys.insert(item.first.Scalar()).second) {
      error_ = Entry(item.first.Scalar(), item.first).Where() + ": given twice";
      return;
    }
  }
}

hal::ConfigEntry YamlFields::Entry(const std::string& key, const YAML::Node& node) const {
  return EntryOf(file_, PathOf(key), node);
}

YAML::Node YamlFields::KeyNode(const std::string& key) const {
  // The key's own mark: a null value's is the next token's line.
  if (node_.IsMap()) {
    for (const auto& item : node_) {
      if (item.first.IsScalar() && item.first.Scalar() == key) return item.first;
    }
  }
  return node_;  // absent: the mapping's
}

void YamlFields::Fail(const std::string& key, const std::string& what) {
  if (!error_.empty()) return;
  error_ = Entry(key, KeyNode(key)).Where() + ": " + what;
}

bool YamlFields::Has(const std::string& key) const { return node_.IsMap() && node_[key]; }

YAML::Node YamlFields::Get(const std::string& key, bool required) {
  if (asked_.insert(key).second) asked_order_.push_back(key);
  if (!ok()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& map = node_;  // const access: a missing key is not inserted
  const YAML::Node n = map[key];
  if (!n && required) {
    if (missing_.empty()) missing_ = Entry(key, node_).Where() + ": missing (required)";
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
  if (n && !(n.IsScalar() && hal::ParseFiniteDouble(n.Scalar(), out)))
    Fail(key, "expected a number, got " + Shown(n));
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
  if (n && !(n.IsScalar() && hal::ParseInt32(n.Scalar(), out)))
    Fail(key, "expected an integer, got " + Shown(n));
}

void YamlFields::Uint64(const std::string& key, unsigned long long* out, bool required) {
  const YAML::Node n = Get(key, required);
  if (n && !(n.IsScalar() && hal::ParseUint64(n.Scalar(), out)))
    Fail(key, "expected a non-negative integer, got " + Shown(n));
}

void YamlFields::Bool(const std::string& key, bool* out, bool required) {
  const YAML::Node n = Get(key, required);
  if (n && !(n.IsScalar() && hal::ParseBool(n.Scalar(), out)))
    Fail(key, "expected true or false, got " + Shown(n));
}

void YamlFields::String(const std::string& key, std::string* out, bool required) {
  const YAML::Node n = Get(key, required);
  if (!n) return;
  if (!n.IsScalar() || n.Scalar().empty()) {
    Fail(key, "expected a non-empty text value");
    return;
  }
  *out = n.Scalar();
}

YAML::Node YamlFields::Node(const std::string& key, bool required) { return Get(key, required); }

bool YamlFields::Finish() {
  if (!error_.empty()) return false;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (asked_.count(key)) continue;
    std::string known;
    for (const std::string& k : asked_order_) known += (known.empty() ? "" : ", ") + k;
    const std::string where = path_.empty() ? "" : " of '" + path_ + "'";
    error_ = Entry(key, kv.first).Where() + ": unknown key (keys" + where + ": " + known + ")";
    return false;
  }
  return missing_.empty();
}

bool FlattenYaml(const YAML::Node& map, const std::string& prefix, const std::string& file,
                 const std::string& base_dir, const std::set<std::string>& kept,
                 std::vector<hal::ConfigEntry>* entries, std::string* error) {
  // Recursion over the sections; `seen` holds full keys ("a.b" written flat and nested is twice).
  struct Walk {
    const std::string& file;
    const std::string& base_dir;
    const std::set<std::string>& kept;
    std::vector<hal::ConfigEntry>* entries;
    std::string* error;
    std::set<std::string> seen;
    bool Map(const YAML::Node& node, const std::string& prefix) {
      for (const auto& item : node) {
        if (!item.first.IsScalar()) {
          *error = WhereOf(file, prefix, item.first) + ": expected a key (a plain word)";
          return false;
        }
        const std::string key = JoinKey(prefix, item.first.Scalar());
        hal::ConfigEntry e = EntryOf(file, key, item.first);
        e.base_dir = base_dir;
        if (!seen.insert(key).second) return hal::FailAt(e, "given twice", error);
        const YAML::Node& value = item.second;
        if (kept.count(key)) {
          if (!value.IsMap()) return hal::FailAt(e, "expected a section", error);
          e.value = "<section>";
          entries->push_back(e);
        } else if (value.IsMap()) {
          if (!Map(value, key)) return false;
        } else if (value.IsScalar()) {
          e.value = value.Scalar();
          entries->push_back(e);
        } else if (value.IsSequence()) {
          return hal::FailAt(e, "expected a single value or a section, got a list", error);
        } else {
          return hal::FailAt(e, "has no value", error);
        }
      }
      return true;
    }
  } walk{file, base_dir, kept, entries, error, {}};
  if (!map.IsMap()) {
    *error = WhereOf(file, prefix, map) + ": expected a mapping of keys to values";
    return false;
  }
  return walk.Map(map, prefix);
}

}  // namespace testbed::config
