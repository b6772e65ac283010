#include "aramis/io/command_line.hpp"

#include <algorithm>
#include <charconv>

#include "aramis/io/csv.hpp"

namespace aramis::io {

namespace {

bool declared(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

CommandLine::CommandLine(const std::vector<std::string>& args, const std::vector<std::string>& options,
                         const std::vector<std::string>& flags) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) {
      positional_.push_back(a);
      continue;
    }
    const std::size_t eq = a.find('=');
    const std::string name = a.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
    if (declared(flags, name)) {
      if (eq != std::string::npos) throw UsageError("option --" + name + " takes no value");
      if (!declared(flags_set_, name)) flags_set_.push_back(name);
    } else if (declared(options, name)) {
      if (eq == std::string::npos && i + 1 >= args.size()) throw UsageError("option --" + name + " needs a value");
      std::string value = eq == std::string::npos ? args[++i] : a.substr(eq + 1);
      if (!values_.emplace(name, std::move(value)).second) throw UsageError("option --" + name + " is given twice");
    } else {
      throw UsageError("unknown option '" + a + "'");
    }
  }
}

std::vector<std::string> CommandLine::arguments(int argc, const char* const* argv) {
  return argc > 1 ? std::vector<std::string>(argv + 1, argv + argc) : std::vector<std::string>();
}

bool CommandLine::flag(const std::string& name) const { return declared(flags_set_, name); }

std::optional<std::string> CommandLine::get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string CommandLine::value(const std::string& name, const std::string& fallback) const {
  return get(name).value_or(fallback);
}

std::string CommandLine::require(const std::string& name) const {
  const auto v = get(name);
  if (!v) throw UsageError("missing required option --" + name);
  return *v;
}

double CommandLine::number(const std::string& name, double fallback) const {
  const auto v = get(name);
  if (!v) return fallback;
  double out = 0.0;
  if (!parseFinite(*v, out)) throw UsageError("option --" + name + ": expects a number, got '" + *v + "'");
  return out;
}

double CommandLine::positive(const std::string& name, double fallback) const {
  const double v = number(name, fallback);
  if (has(name) && !(v > 0.0))
    throw UsageError("option --" + name + ": expects a number > 0, got '" + *get(name) + "'");
  return v;
}

double CommandLine::atLeast(const std::string& name, double fallback, double min) const {
  const double v = number(name, fallback);
  if (has(name) && !(v >= min))
    throw UsageError("option --" + name + ": expects a number >= " + formatNumber(min) + ", got '" + *get(name) + "'");
  return v;
}

double CommandLine::numberIn(const std::string& name, double fallback, double lo, double hi) const {
  const double v = number(name, fallback);
  if (has(name) && !(v >= lo && v <= hi)) throw UsageError("option --" + name + ": " + formatRange(v, lo, hi));
  return v;
}

long long CommandLine::integer(const std::string& name, long long fallback, long long lo, long long hi) const {
  const auto text = get(name);
  if (!text) return fallback;
  long long v = 0;
  const char* begin = text->data();
  const char* end = begin + text->size();
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  const bool digits = !text->empty() && std::all_of(begin, end, [](char c) { return c >= '0' && c <= '9'; });
  if (!digits || ec != std::errc() || ptr != end || v < lo || v > hi)
    throw UsageError("option --" + name + ": expects a whole number from " + std::to_string(lo) + " to " +
                     std::to_string(hi) + ", got '" + *text + "'");
  return v;
}

void CommandLine::noPositional() const {
  if (!positional_.empty()) throw UsageError("unexpected argument '" + positional_.front() + "'");
}

}  // namespace aramis::io
