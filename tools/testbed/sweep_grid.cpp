#include "tools/testbed/sweep_grid.hpp"

#include <yaml-cpp/yaml.h>

#include "config/yaml_fields.hpp"
#include "hal/atomic_file.hpp"

namespace testbed::cli {
namespace {

using config::YamlFields;

bool Failed(const YamlFields& f, std::string* error) {
  *error = f.error();
  return false;
}

// A mapping of scalars, in file order.
bool ReadPairs(const YAML::Node& node, const std::string& file, const std::string& where,
               std::vector<std::pair<std::string, std::string>>* out, std::string* error) {
  YamlFields f(node, file, where);
  if (!f.ok()) return Failed(f, error);
  for (const auto& item : node) {
    std::string value;
    f.String(item.first.Scalar(), &value, true);
    out->emplace_back(item.first.Scalar(), value);
  }
  return f.Finish() || Failed(f, error);
}

bool ReadRun(const YAML::Node& node, const std::string& file, const std::string& path,
             SweepRun* run, std::string* error) {
  YamlFields f(node, file, path);
  f.String("name", &run->name, true);
  f.String("scenario", &run->scenario, true);
  f.String("scenario_path", &run->scenario_path, true);
  f.Uint64("seed", &run->seed, true);
  const YAML::Node set = f.Node("set");
  if (!f.Finish()) return Failed(f, error);
  return !set || ReadPairs(set, file, f.PathOf("set"), &run->set, error);
}

}  // namespace

std::string SweepGridYaml(const SweepGrid& grid) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << grid.name;
  if (!grid.robot.empty()) out << YAML::Key << "robot" << YAML::Value << grid.robot;
  out << YAML::Key << "threads" << YAML::Value << grid.threads;
  if (!grid.duration.empty()) out << YAML::Key << "duration" << YAML::Value << grid.duration;
  out << YAML::Key << "swept" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const std::string& k : grid.swept_keys) out << k;
  out << YAML::EndSeq;
  out << YAML::Key << "constants" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : grid.constants) out << YAML::Key << k << YAML::Value << v;
  out << YAML::EndMap;
  out << YAML::Key << "runs" << YAML::Value << YAML::BeginSeq;
  for (const SweepRun& r : grid.runs) {
    out << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << r.name;
    out << YAML::Key << "scenario" << YAML::Value << r.scenario;
    out << YAML::Key << "scenario_path" << YAML::Value << r.scenario_path;
    out << YAML::Key << "seed" << YAML::Value << r.seed;
    out << YAML::Key << "set" << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const auto& [k, v] : r.set) out << YAML::Key << k << YAML::Value << v;
    out << YAML::EndMap << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return "# Written by `testbed sweep`: the runs `testbed sweep --collect` summarises, in "
         "order.\n" +
         std::string(out.c_str()) + "\n";
}

bool WriteSweepGrid(const std::string& dir, const SweepGrid& grid, std::string* error) {
  return hal::WriteFileAtomically(dir + "/grid.yaml", SweepGridYaml(grid), error);
}

bool ReadSweepGrid(const std::string& dir, SweepGrid* grid, std::string* error) {
  *grid = SweepGrid{};
  const std::string file = dir + "/grid.yaml";
  YAML::Node root;
  if (!config::LoadYamlFile(file, "sweep grid", &root, error)) {
    *error += " (not a sweep folder? `testbed sweep SPEC.yaml --out DIR` writes it)";
    return false;
  }
  YamlFields f(root, file, "");
  f.String("name", &grid->name, true);
  f.String("robot", &grid->robot);
  f.Int("threads", &grid->threads, true);
  f.String("duration", &grid->duration);
  const YAML::Node swept = f.Node("swept", true);
  const YAML::Node constants = f.Node("constants", true);
  const YAML::Node runs = f.Node("runs", true);
  if (!f.Finish()) return Failed(f, error);
  if (!swept.IsSequence() || !runs.IsSequence()) {
    *error = config::WhereOf(file, "", root) + ": 'swept' and 'runs' must be lists";
    return false;
  }
  for (const YAML::Node& k : swept) grid->swept_keys.push_back(k.Scalar());
  if (constants.size() > 0 && !ReadPairs(constants, file, "constants", &grid->constants, error))
    return false;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SweepRun run;
    if (!ReadRun(runs[i], file, config::ItemKey("runs", i), &run, error)) return false;
    grid->runs.push_back(std::move(run));
  }
  return true;
}

}  // namespace testbed::cli
