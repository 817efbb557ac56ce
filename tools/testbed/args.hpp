// A small command-line parser shared by every `testbed` subcommand: declare options, parse, read.
// Errors (unknown option, missing value, bad number, an option or flag given twice that does not
// repeat) are reported as "testbed CMD: ..." and make
// Parse() return false, so the subcommand exits non-zero.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace testbed::cli {

class Args {
 public:
  /// `command` is e.g. "replay"; `usage` the one-line synopsis; `description` a paragraph for
  /// --help.
  Args(std::string command, std::string usage, std::string description);

  /// Declares `--name VALUE`. An empty `default_value` with `required` makes it mandatory.
  void AddOption(const std::string& name, const std::string& help,
                 const std::string& default_value = "", bool required = false);
  /// Declares `--name VALUE` that may repeat (e.g. --set key=value).
  void AddRepeated(const std::string& name, const std::string& help);
  /// Declares a boolean `--name`.
  void AddFlag(const std::string& name, const std::string& help);
  /// Declares positional arguments by name (all required).
  void AddPositional(const std::string& name, const std::string& help);

  /// Parses argv[1..argc) (argv[0] is the subcommand name). Returns false on error or after
  /// printing --help; `exit_code()` then says what the subcommand should return (0 for --help, 2
  /// for errors).
  bool Parse(int argc, char** argv);
  int exit_code() const { return exit_code_; }

  std::string Get(const std::string& name) const;
  bool Has(const std::string& name) const;  ///< given on the command line (or a flag that was set)
  bool Flag(const std::string& name) const;
  std::vector<std::string> GetAll(const std::string& name) const;
  std::string Positional(const std::string& name) const;

  /// Numeric getters: print "testbed CMD: --name expects ..." and return false on a bad value.
  bool GetInt(const std::string& name, int* out) const;
  bool GetUint64(const std::string& name, unsigned long long* out) const;
  bool GetDouble(const std::string& name, double* out) const;

  std::string HelpText() const;
  void PrintError(const std::string& message) const;

 private:
  struct Spec {
    std::string help;
    std::string default_value;
    bool required = false;
    bool repeated = false;
    bool flag = false;
  };
  std::string command_, usage_, description_;
  std::vector<std::string> order_;
  std::map<std::string, Spec> specs_;
  std::vector<std::pair<std::string, std::string>> positional_specs_;
  std::map<std::string, std::vector<std::string>> values_;
  std::map<std::string, std::string> positionals_;
  int exit_code_ = 0;
};

}  // namespace testbed::cli
