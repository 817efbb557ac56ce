#include "tools/testbed/args.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace testbed::cli {

Args::Args(std::string command, std::string usage, std::string description)
    : command_(std::move(command)),
      usage_(std::move(usage)),
      description_(std::move(description)) {}

void Args::AddOption(const std::string& name, const std::string& help,
                     const std::string& default_value, bool required) {
  order_.push_back(name);
  specs_[name] = Spec{help, default_value, required, false, false};
}

void Args::AddRepeated(const std::string& name, const std::string& help) {
  order_.push_back(name);
  specs_[name] = Spec{help, "", false, true, false};
}

void Args::AddFlag(const std::string& name, const std::string& help) {
  order_.push_back(name);
  specs_[name] = Spec{help, "", false, false, true};
}

void Args::AddPositional(const std::string& name, const std::string& help) {
  positional_specs_.emplace_back(name, help);
}

void Args::PrintError(const std::string& message) const {
  std::fprintf(stderr, "testbed %s: %s\n", command_.c_str(), message.c_str());
}

bool Args::Parse(int argc, char** argv) {
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::fputs(HelpText().c_str(), stdout);
      exit_code_ = 0;
      return false;
    }
    if (arg.rfind("--", 0) != 0) {
      positional.push_back(arg);
      continue;
    }
    std::string name = arg.substr(2), value;
    bool has_inline_value = false;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_inline_value = true;
    }
    const auto it = specs_.find(name);
    if (it == specs_.end()) {
      PrintError("unknown option --" + name + " (see --help)");
      exit_code_ = 2;
      return false;
    }
    if (!it->second.repeated && values_.count(name)) {
      PrintError("--" + name + " given twice (it takes one value: which one was meant?)");
      exit_code_ = 2;
      return false;
    }
    if (it->second.flag) {
      if (has_inline_value) {
        PrintError("--" + name + " takes no value");
        exit_code_ = 2;
        return false;
      }
      values_[name] = {"1"};
      continue;
    }
    if (!has_inline_value) {
      if (i + 1 >= argc) {
        PrintError("--" + name + " expects a value");
        exit_code_ = 2;
        return false;
      }
      value = argv[++i];
    }
    if (it->second.repeated) {
      values_[name].push_back(value);
    } else {
      values_[name] = {value};
    }
  }
  if (positional.size() != positional_specs_.size()) {
    PrintError("expected " + std::to_string(positional_specs_.size()) +
               " positional argument(s), got " + std::to_string(positional.size()) +
               "\nusage: " + usage_);
    exit_code_ = 2;
    return false;
  }
  for (size_t i = 0; i < positional.size(); ++i)
    positionals_[positional_specs_[i].first] = positional[i];
  for (const auto& [name, spec] : specs_) {
    if (spec.required && !values_.count(name)) {
      PrintError("missing required option --" + name + "\nusage: " + usage_);
      exit_code_ = 2;
      return false;
    }
  }
  return true;
}

std::string Args::Get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it != values_.end() && !it->second.empty()) return it->second.back();
  const auto spec = specs_.find(name);
  return spec == specs_.end() ? std::string() : spec->second.default_value;
}

bool Args::Has(const std::string& name) const { return values_.count(name) > 0; }
bool Args::Flag(const std::string& name) const { return values_.count(name) > 0; }

std::vector<std::string> Args::GetAll(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

std::string Args::Positional(const std::string& name) const {
  const auto it = positionals_.find(name);
  return it == positionals_.end() ? std::string() : it->second;
}

bool Args::GetInt(const std::string& name, int* out) const {
  const std::string text = Get(name);
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < -2147483647L || v > 2147483647L) {
    PrintError("--" + name + " expects an integer, got '" + text + "'");
    return false;
  }
  *out = static_cast<int>(v);
  return true;
}

bool Args::GetUint64(const std::string& name, unsigned long long* out) const {
  const std::string text = Get(name);
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || *end != '\0' || errno != 0) {
    PrintError("--" + name + " expects a non-negative integer, got '" + text + "'");
    return false;
  }
  *out = v;
  return true;
}

bool Args::GetDouble(const std::string& name, double* out) const {
  const std::string text = Get(name);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0) {
    PrintError("--" + name + " expects a number, got '" + text + "'");
    return false;
  }
  *out = v;
  return true;
}

std::string Args::HelpText() const {
  std::ostringstream out;
  out << "usage: " << usage_ << "\n\n" << description_ << "\n";
  if (!positional_specs_.empty() || !order_.empty()) out << "\n";
  for (const auto& [name, help] : positional_specs_)
    out << "  " << name << "\n      " << help << "\n";
  for (const auto& name : order_) {
    const Spec& s = specs_.at(name);
    out << "  --" << name << (s.flag ? "" : " VALUE") << (s.repeated ? " (repeatable)" : "")
        << "\n      " << s.help;
    if (!s.default_value.empty()) out << " [default: " << s.default_value << "]";
    if (s.required) out << " [required]";
    out << "\n";
  }
  out << "  --help\n      print this help\n";
  return out.str();
}

}  // namespace testbed::cli
