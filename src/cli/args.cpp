#include <algorithm>
#include <charconv>
#include <cmath>

#include "aramis/io/csv.hpp"
#include "aramis/model/json_reader.hpp"
#include "cli.hpp"

namespace aramis::cli {

namespace {

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

}  // namespace

Args::Args(const std::vector<std::string>& argv, const std::vector<std::string>& options,
           const std::vector<std::string>& flags) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
    } else if (a.rfind("--", 0) == 0) {
      const std::string name = a.substr(2);
      if (contains(flags, name)) {
        flags_set_.push_back(name);
      } else if (contains(options, name)) {
        if (i + 1 >= argv.size()) throw UsageError("option --" + name + " needs a value");
        if (!values_.emplace(name, argv[i + 1]).second) throw UsageError("option --" + name + " is given twice");
        ++i;
      } else {
        throw UsageError("unknown option '" + a + "'");
      }
    } else {
      positional_.push_back(a);
    }
  }
}

bool Args::flag(const std::string& name) const { return contains(flags_set_, name); }

std::optional<std::string> Args::get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::require(const std::string& name) const {
  const auto v = get(name);
  if (!v) throw UsageError("missing required option --" + name);
  return *v;
}

double Args::number(const std::string& name, double fallback) const {
  const auto v = get(name);
  if (!v) return fallback;
  double out = 0.0;
  if (!io::parseFinite(*v, out)) throw UsageError("option --" + name + ": '" + *v + "' is not a number");
  return out;
}

double Args::numberIn(const std::string& name, double fallback, double lo, double hi) const {
  const double v = number(name, fallback);
  if (get(name) && !(v >= lo && v <= hi)) throw UsageError("option --" + name + ": " + formatRange(v, lo, hi));
  return v;
}

long long Args::integer(const std::string& name, long long fallback, long long lo, long long hi) const {
  const auto text = get(name);
  if (!text) return fallback;
  long long v = 0;
  const char* begin = text->data();
  const char* end = begin + text->size();
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  const bool digits = !text->empty() && std::all_of(begin, end, [](char c) { return c >= '0' && c <= '9'; });
  if (!digits || ec != std::errc() || ptr != end || v < lo || v > hi)
    throw UsageError("option --" + name + ": '" + *text + "' is not a whole number from " + std::to_string(lo) +
                     " to " + std::to_string(hi));
  return v;
}

}  // namespace aramis::cli
