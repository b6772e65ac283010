#include <algorithm>
#include <cmath>

#include "aramis/io/csv.hpp"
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
        values_[name] = argv[++i];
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

}  // namespace aramis::cli
