// synth-demo: a synthetic knot-tying demonstration (docs/skill.md "The shipped knot task") in format 1 and
// its ground truth (each learned tasklet's true end-time window), docs/skill.md.
//   synth-demo --out DEMO.csv [--truth TRUTH.json] [--seed N] [--rate HZ] [--rpy-deg R,P,Y |
//              --rotation QW,QX,QY,QZ] [--translation X,Y,Z] [--speed-variation F] [--tremor MM]
//              [--idle-start S] [--idle-end S] [--loops L] [--time-offset S] [--pre-grasp]
//              [--thread-end X,Y,Z] [--speed MM_S] [--style min-jerk|constant] [--radius MM]
//              [--side-tilt-deg D] [--sync-scale K] [--sync-rotation-deg D] [--sync-flip]
//              [--left-drift MM] [--dwell S] [--time-jitter F] [--hesitation-s S]
//              [--fault missing-grasp|non-planar|truncated|truncated-grasp|hesitation|toggle[,...]]
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "aramis/io/csv.hpp"
#include "aramis/io/trajectory_csv.hpp"
#include "aramis/skill/demo_synth.hpp"

namespace {

std::vector<double> numbers(const std::string& flag, const std::string& text, std::size_t n) {
  std::vector<double> out;
  for (const std::string& cell : aramis::io::splitCsvLine(text)) {
    double v = 0;
    if (!aramis::io::parseFinite(cell, v)) {
      std::string what = flag;
      what += ": '";
      what += cell;
      what += "' is not a number";
      throw std::invalid_argument(what);
    }
    out.push_back(v);
  }
  if (out.size() != n) throw std::invalid_argument(flag + " needs " + std::to_string(n) + " comma-separated numbers");
  return out;
}

// The widened options that take one number: flag -> key of synthOptionsFromJson (docs/skill.md).
const char* numberKey(const std::string& flag) {
  static const std::vector<std::pair<std::string, const char*>> keys{{"--speed", "speed"},
                                                                     {"--radius", "radius"},
                                                                     {"--side-tilt-deg", "side_tilt_deg"},
                                                                     {"--sync-scale", "sync_scale"},
                                                                     {"--sync-rotation-deg", "sync_rotation_deg"},
                                                                     {"--left-drift", "left_drift"},
                                                                     {"--dwell", "dwell"},
                                                                     {"--time-jitter", "time_jitter"},
                                                                     {"--hesitation-s", "hesitation_s"}};
  for (const auto& [f, key] : keys)
    if (f == flag) return key;
  return nullptr;
}

int usage(int code) {
  std::fprintf(code ? stderr : stdout,
               "usage: synth-demo --out DEMO.csv [--truth TRUTH.json] [--seed N] [--rate HZ]\n"
               "       [--rpy-deg R,P,Y | --rotation QW,QX,QY,QZ] [--translation X,Y,Z] [--speed-variation F]\n"
               "       [--tremor MM] [--idle-start S] [--idle-end S] [--loops L] [--time-offset S] [--pre-grasp]\n"
               "       [--thread-end X,Y,Z] [--speed MM_S] [--style min-jerk|constant] [--radius MM]\n"
               "       [--side-tilt-deg D] [--sync-scale K] [--sync-rotation-deg D] [--sync-flip]\n"
               "       [--left-drift MM] [--dwell S] [--time-jitter F] [--hesitation-s S]\n"
               "       [--fault missing-grasp|non-planar|truncated|truncated-grasp|hesitation|toggle[,...]]\n");
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    nlohmann::json opt = nlohmann::json::object();
    std::string out, truth;
    const std::vector<std::string> a(argv + 1, argv + argc);
    auto value = [&](std::size_t& i) {
      if (i + 1 >= a.size()) throw std::invalid_argument(a[i] + " needs a value");
      return a[++i];
    };
    auto number = [&](std::size_t& i) { return numbers(a[i], value(i), 1)[0]; };
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string& f = a[i];
      if (f == "--help" || f == "-h") return usage(0);
      if (f == "--out")
        out = value(i);
      else if (f == "--truth")
        truth = value(i);
      else if (f == "--seed")
        opt["seed"] = static_cast<std::uint64_t>(number(i));
      else if (f == "--rate")
        opt["rate"] = number(i);
      else if (f == "--rpy-deg")
        opt["rpy_deg"] = numbers(f, value(i), 3);
      else if (f == "--rotation")
        opt["rotation"] = numbers(f, value(i), 4);
      else if (f == "--translation")
        opt["translation"] = numbers(f, value(i), 3);
      else if (f == "--speed-variation")
        opt["speed_variation"] = number(i);
      else if (f == "--tremor")
        opt["tremor"] = number(i);
      else if (f == "--idle-start")
        opt["idle_start"] = number(i);
      else if (f == "--idle-end")
        opt["idle_end"] = number(i);
      else if (f == "--thread-end")
        opt["thread_end"] = numbers(f, value(i), 3);
      else if (f == "--loops")
        opt["loops"] = number(i);
      else if (f == "--time-offset")
        opt["time_offset"] = number(i);
      else if (f == "--pre-grasp")
        opt["pre_grasp"] = true;
      else if (f == "--sync-flip")
        opt["sync_flip"] = true;
      else if (f == "--style")
        opt["style"] = value(i);
      else if (const char* key = numberKey(f))
        opt[key] = number(i);
      else if (f == "--fault") {
        for (std::string name : aramis::io::splitCsvLine(value(i))) {
          for (char& c : name)
            if (c == '-') c = '_';
          if (name != "missing_grasp" && name != "non_planar" && name != "truncated" && name != "truncated_grasp" &&
              name != "hesitation" && name != "toggle")
            throw std::invalid_argument("unknown fault '" + name + "'");
          opt[name] = true;
        }
      } else {
        throw std::invalid_argument("unknown option '" + f + "'");
      }
    }
    if (out.empty()) return usage(2);
    const aramis::skill::SynthOptions o = aramis::skill::synthOptionsFromJson(opt);
    if (!(o.rate_hz >= 10.0 && o.rate_hz <= 5000.0)) throw std::invalid_argument("--rate must be 10..5000 Hz");
    const aramis::skill::SynthDemo demo = aramis::skill::synthesizeKnotDemo(o);
    aramis::io::writeTrajectoryCsv(out, demo.recording);
    if (!truth.empty()) {
      aramis::io::AtomicFile file(truth);
      std::fprintf(file.handle(), "%s\n", demo.truthJson().dump(2).c_str());
      file.commit();
    }
    std::printf("{\"rows\":%zu,\"valid\":%s}\n", demo.recording.rowCount(), demo.valid ? "true" : "false");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "synth-demo: " << e.what() << "\n";
    return 2;
  }
}
