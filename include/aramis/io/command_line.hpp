#pragma once
// The one command-line option parser of the programs (aramis-cli, the GUI, aramis-simrobot and the tools):
// `--name value` and `--name=value` for the options a program declares, `--name` for its flags, `-h`/`--help`,
// and positional arguments (anything not starting with "--"). Every mistake is a UsageError whose message names
// the option: "unknown option '--x'", "option --x needs a value", "option --x is given twice", "option --x takes
// no value", "missing required option --x", "option --x: expects a number, got 'abc'", "option --x: 7 is outside
// the allowed range [0, 5]". The programs print it and exit 2 (docs/cli.md "Exit codes (every command)").
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace aramis::io {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CommandLine {
 public:
  // `args` without the program name; `options` take a value, `flags` do not (names without the dashes).
  CommandLine(const std::vector<std::string>& args, const std::vector<std::string>& options,
              const std::vector<std::string>& flags = {});
  // argv[1 .. argc) of main().
  static std::vector<std::string> arguments(int argc, const char* const* argv);

  bool help() const { return help_; }
  bool flag(const std::string& name) const;
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::optional<std::string> get(const std::string& name) const;
  std::string value(const std::string& name, const std::string& fallback) const;
  std::string require(const std::string& name) const;
  // A finite number (`fallback` when the option is not given).
  double number(const std::string& name, double fallback) const;
  // A number > 0, or >= `min` ("option --x: expects a number > 0, got '-1'").
  double positive(const std::string& name, double fallback) const;
  double atLeast(const std::string& name, double fallback, double min) const;
  // A number within [lo, hi] (the message names the option, the value and the range).
  double numberIn(const std::string& name, double fallback, double lo, double hi) const;
  // A whole number within [lo, hi], written as digits (no sign, fraction or exponent); the message quotes the
  // text as given ("99999999999999999999", not an overflowed value).
  long long integer(const std::string& name, long long fallback, long long lo, long long hi) const;
  const std::vector<std::string>& positional() const { return positional_; }
  // UsageError "unexpected argument 'x'" when any positional argument was given.
  void noPositional() const;
  const std::map<std::string, std::string>& values() const { return values_; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> flags_set_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

}  // namespace aramis::io
