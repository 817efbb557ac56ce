#include "tools/testbed/sweep_spec.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <utility>

#include "config/yaml_fields.hpp"
#include "hal/file_paths.hpp"
#include "hal/text_number.hpp"

namespace testbed::cli {
namespace {

constexpr unsigned long long kMaxSeeds = 100000;  // a typo guard for `seeds: {from, to}`
constexpr std::size_t kMaxNameLength = 120;

using config::YamlFields;

// "FILE:LINE: key 'KEY': what" at `node`.
std::string At(const std::string& file, const YAML::Node& node, const std::string& key,
               const std::string& what) {
  return config::WhereOf(file, key, node) + ": " + what;
}

// A non-empty sequence of distinct non-empty scalars (`one_ok`: a lone scalar is a 1-list).
bool ReadScalars(const std::string& file, const YAML::Node& node, const std::string& key,
                 bool one_ok, std::vector<std::string>* out, std::string* error) {
  if (one_ok && node.IsScalar()) {
    out->push_back(node.Scalar());
    return true;
  }
  if (!node.IsSequence()) {
    *error =
        At(file, node, key, one_ok ? "expected a value or a list of values" : "expected a list");
    return false;
  }
  if (node.size() == 0) {
    *error = At(file, node, key, "the list is empty");
    return false;
  }
  std::set<std::string> seen;
  for (const YAML::Node& item : node) {
    if (!item.IsScalar() || item.Scalar().empty()) {
      *error = At(file, item, key, "expected plain values in its list");
      return false;
    }
    if (!seen.insert(item.Scalar()).second) {
      *error = At(file, item, key, "'" + item.Scalar() + "' is listed twice");
      return false;
    }
    out->push_back(item.Scalar());
  }
  return true;
}

bool ReadSeeds(const std::string& file, const YAML::Node& node, SweepSpec* spec,
               std::string* error) {
  if (node.IsMap()) {
    YamlFields f(node, file, "seeds");
    unsigned long long from = 0, to = 0;
    f.Uint64("from", &from, true);
    f.Uint64("to", &to, true);
    if (f.Finish() && to < from) f.Fail("to", "must not be below from");
    if (f.ok() && to - from >= kMaxSeeds)
      f.Fail("to", "gives more than " + std::to_string(kMaxSeeds) + " seeds");
    if (!f.ok()) {
      *error = f.error();
      return false;
    }
    for (unsigned long long s = from;; ++s) {
      spec->seeds.push_back(s);
      if (s == to) break;
    }
    return true;
  }
  std::vector<std::string> texts;
  if (!ReadScalars(file, node, "seeds", false, &texts, error)) return false;
  std::size_t i = 0;
  for (const YAML::Node& item : node) {
    unsigned long long seed = 0;
    if (!hal::ParseUint64(texts[i++], &seed)) {
      *error =
          At(file, item, "seeds", "expected non-negative integers, got '" + item.Scalar() + "'");
      return false;
    }
    spec->seeds.push_back(seed);
  }
  return true;
}

bool ReadSet(const std::string& file, const YAML::Node& node, SweepSpec* spec, std::string* error) {
  YamlFields f(node, file, "set");
  if (!f.ok()) {
    *error = f.error();
    return false;
  }
  for (const auto& item : node) {
    const std::string key = item.first.Scalar();
    if (item.second.IsNull()) {  // at the key: a null's own mark is the next token's line
      *error = At(file, item.first, "set." + key, "has no value");
      return false;
    }
    const YAML::Node values = f.Node(key);  // marks the key as known
    if (!f.ok()) break;
    if (key.empty() || key.find_first_of("= \t\n") != std::string::npos) {
      *error = At(file, item.first, "set", "'" + key + "' is not a --set key");
      return false;
    }
    SweepOption option{key, {}};
    if (!ReadScalars(file, values, "set." + key, true, &option.values, error)) return false;
    spec->set.push_back(std::move(option));
  }
  if (!f.Finish()) {
    *error = f.error();
    return false;
  }
  return true;
}

std::string Absolute(const std::string& base_dir, const std::string& path) {
  const std::filesystem::path p(hal::ResolvePath(base_dir, path));
  return std::filesystem::absolute(p).lexically_normal().string();
}

std::string Stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

std::uint32_t Fnv1a(const std::string& text) {
  std::uint32_t h = 2166136261u;
  for (unsigned char c : text) h = (h ^ c) * 16777619u;
  return h;
}

std::string Shortened(const std::string& name) {
  if (name.size() <= kMaxNameLength) return name;
  char hash[16];
  std::snprintf(hash, sizeof hash, "~%08x", static_cast<unsigned>(Fnv1a(name)));
  return name.substr(0, kMaxNameLength - 9) + hash;
}

}  // namespace

std::string SanitizeName(const std::string& text) {
  std::string out = text.empty() ? "_" : text;
  for (char& c : out) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '=' || c == '+' || c == '-';
    if (!keep) c = '_';
  }
  return out;
}

bool LoadSweepSpec(const std::string& path, SweepSpec* spec, std::string* error) {
  *spec = SweepSpec{};
  YAML::Node root;
  if (!config::LoadYamlFile(path, "sweep spec", &root, error)) return false;
  YamlFields f(root, path, "");
  f.String("name", &spec->name);
  const YAML::Node scenarios = f.Node("scenarios", true);
  const YAML::Node seeds = f.Node("seeds", true);
  f.String("robot", &spec->robot);
  f.Int("threads", &spec->threads);
  if (f.ok() && spec->threads < 1) f.Fail("threads", "must be at least 1");
  double duration = 0.0;
  f.NonNegativeDouble("duration", &duration);
  if (f.ok() && f.Has("duration")) spec->duration = std::as_const(root)["duration"].Scalar();
  const YAML::Node set = f.Node("set");
  if (!f.Finish()) {
    *error = f.error();
    return false;
  }
  const std::string base = hal::ParentDirectory(path);
  if (!ReadScalars(path, scenarios, "scenarios", false, &spec->scenarios, error) ||
      !ReadSeeds(path, seeds, spec, error) || (set && !ReadSet(path, set, spec, error)))
    return false;
  for (const std::string& s : spec->scenarios) spec->scenario_paths.push_back(Absolute(base, s));
  if (!spec->robot.empty()) spec->robot = Absolute(base, spec->robot);
  if (spec->name.empty()) spec->name = Stem(path);
  return true;
}

SweepGrid ExpandSweep(const SweepSpec& spec) {
  SweepGrid grid;
  grid.name = spec.name;
  grid.robot = spec.robot;
  grid.threads = spec.threads;
  grid.duration = spec.duration;
  std::vector<const SweepOption*> swept;
  for (const SweepOption& o : spec.set) {
    if (o.values.size() > 1) {
      grid.swept_keys.push_back(o.key);
      swept.push_back(&o);
    } else {
      grid.constants.emplace_back(o.key, o.values.front());
    }
  }
  std::size_t combinations = 1;
  for (const SweepOption* o : swept) combinations *= o->values.size();
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s) {
    for (const unsigned long long seed : spec.seeds) {
      for (std::size_t c = 0; c < combinations; ++c) {
        SweepRun run{"", spec.scenarios[s], spec.scenario_paths[s], seed, {}};
        // Mixed radix, the last swept key fastest.
        std::vector<std::size_t> digit(swept.size());
        std::size_t rest = c;
        for (std::size_t k = swept.size(); k-- > 0;) {
          digit[k] = rest % swept[k]->values.size();
          rest /= swept[k]->values.size();
        }
        std::string name = Stem(spec.scenarios[s]) + "__seed" + std::to_string(seed);
        std::size_t k = 0;
        for (const SweepOption& o : spec.set) {
          if (o.values.size() == 1) {
            run.set.emplace_back(o.key, o.values.front());
            continue;
          }
          const std::string& value = o.values[digit[k++]];
          run.set.emplace_back(o.key, value);
          name += "__" + o.key + "=" + value;
        }
        run.name = Shortened(SanitizeName(name));
        grid.runs.push_back(std::move(run));
      }
    }
  }
  std::map<std::string, int> count;
  for (const SweepRun& r : grid.runs) ++count[r.name];
  for (std::size_t i = 0; i < grid.runs.size(); ++i)
    if (count[grid.runs[i].name] > 1) grid.runs[i].name += "__" + std::to_string(i);
  return grid;
}

}  // namespace testbed::cli
