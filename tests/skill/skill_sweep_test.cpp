// The learning swept over the synthesizer's widened space (docs/skill.md "Sweep"): regions of
// tip speed x loops x rate x sync scale, plus one region per fault, a few seeds each. Every
// demonstration is decomposed by the search (decompose) and by the thesis' greedy scan
// (decomposeGreedy), both after prepare as in learnDemonstration, and each answer is judged against
// the synthesizer's truth by this file's own code. Asserted: the search is at least as good as the
// greedy scan in every region and right on every demonstration.
//
// ARAMIS_SWEEP_SEEDS=N runs N seeds per region (default 5) for a wider run outside the suite;
// ARAMIS_SWEEP_DUMP=DIR writes every demonstration the search gets wrong (DIR/<region>-<seed>.csv and
// .truth.json) for a look with aramis-cli skill learn.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include "aramis/skill/demo_synth.hpp"
#include "aramis/skill/learner.hpp"

namespace aramis::skill {
namespace {

enum class Fault { kNone, kHesitation, kToggle, kMissingGrasp, kNonPlanar, kTruncated, kTruncatedGrasp };

struct Range {
  double lo, hi;
};
struct Region {
  std::string name;
  Range speed, loops, rate, sync;
  Fault fault = Fault::kNone;
};

constexpr Range kSlow{8, 12}, kMid{12, 20}, kFast{20, 30}, kAllSpeeds{8, 30};
constexpr Range kLoopsLow{1.05, 1.4}, kLoopsHigh{1.4, 1.8}, kAllLoops{1.05, 1.8};
constexpr Range kRateLow{30, 100}, kRateHigh{100, 1000}, kAllRates{30, 1000};
constexpr Range kSyncLow{0.3, 0.5}, kSyncHigh{0.5, 0.7}, kAllSync{0.3, 0.7};

std::vector<Region> regions() {
  std::vector<Region> out;
  const std::vector<std::pair<std::string, Range>> speeds{{"slow", kSlow}, {"mid", kMid}, {"fast", kFast}};
  for (const auto& [sn, speed] : speeds)
    for (const auto& [ln, loops] : {std::pair{"loops-low", kLoopsLow}, std::pair{"loops-high", kLoopsHigh}})
      for (const auto& [rn, rate] : {std::pair{"rate-low", kRateLow}, std::pair{"rate-high", kRateHigh}})
        for (const auto& [yn, sync] : {std::pair{"sync-low", kSyncLow}, std::pair{"sync-high", kSyncHigh}})
          out.push_back({sn + "/" + ln + "/" + rn + "/" + yn, speed, loops, rate, sync});
  const std::vector<std::pair<std::string, Fault>> faults{
      {"hesitation", Fault::kHesitation},      {"toggle", Fault::kToggle},
      {"missing-grasp", Fault::kMissingGrasp}, {"non-planar", Fault::kNonPlanar},
      {"truncated", Fault::kTruncated},        {"truncated-grasp", Fault::kTruncatedGrasp}};
  for (const auto& [fn, fault] : faults) out.push_back({fn, kAllSpeeds, kAllLoops, kAllRates, kAllSync, fault});
  return out;
}

class Draw {
 public:
  explicit Draw(std::uint64_t seed) : gen_(seed * 0x2545F4914F6CDD1DULL + 3) {}
  double in(Range r) { return std::uniform_real_distribution<double>(r.lo, r.hi)(gen_); }
  double logIn(Range r) { return std::exp(in({std::log(r.lo), std::log(r.hi)})); }
  bool coin() { return in({0, 1}) < 0.5; }

 private:
  std::mt19937_64 gen_;
};

void applyFault(SynthOptions& o, Fault f, Draw& d) {
  o.hesitation = f == Fault::kHesitation;
  if (o.hesitation) o.hesitation_s = d.in({0.35, 0.75});
  o.toggle = f == Fault::kToggle;
  o.missing_grasp = f == Fault::kMissingGrasp;
  o.non_planar = f == Fault::kNonPlanar;
  o.truncated = f == Fault::kTruncated || f == Fault::kTruncatedGrasp;
  o.truncate_in_grasp = f == Fault::kTruncatedGrasp;
}

// One demonstration of a region: the region's ranges, everything else drawn over its whole range.
SynthOptions optionsFor(const Region& r, std::uint64_t seed, std::size_t index) {
  Draw d(seed);
  SynthOptions o;
  o.seed = seed;
  o.speed_mm_s = d.in(r.speed);
  o.loops = d.in(r.loops);
  o.rate_hz = d.logIn(r.rate);
  o.sync_scale = d.in(r.sync);
  o.style = index % 2 ? SpeedStyle::kConstant : SpeedStyle::kMinJerk;
  o.time_jitter = (index / 2) % 2 ? d.in({0.05, 0.15}) : 0.0;  // jittered per track, or equal-time rows
  o.sync_rotation_deg = d.in({-15, 15});
  o.sync_flip = o.sync_scale <= 0.5 && d.coin();  // a reflected copy keeps the winding only below half size
  o.dwell_s = d.in({0.3, 0.6});
  o.left_drift_mm = d.in({0, 3});
  o.radius_mm = d.in({6, 14});
  o.side_tilt_deg = d.in({35, 60});
  o.tremor_mm = d.in({0.1, 0.5});
  o.speed_variation = d.in({0, 0.25});
  o.rotation = Eigen::AngleAxisd(d.in({-3.14, 3.14}), Eigen::Vector3d::UnitY()) *
               Eigen::AngleAxisd(d.in({-0.44, 0.44}), Eigen::Vector3d::UnitX()) *
               Eigen::AngleAxisd(d.in({-0.44, 0.44}), Eigen::Vector3d::UnitZ());
  o.translation = Eigen::Vector3d(d.in({-200, 200}), d.in({50, 300}), d.in({-200, 200}));
  o.time_offset_s = d.in({-50, 5000});
  o.idle_start_s = d.in({0.5, 2.5});
  o.idle_end_s = d.in({0.5, 2.5});
  o.pre_grasp = index % 4 == 1;
  applyFault(o, r.fault, d);
  return o;
}

std::string describe(const SynthOptions& o) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "seed %llu: %.1f mm/s %s, %.2f loops, r %.1f mm, %.0f Hz %s, sync %.2f rot %+.0f deg%s, dwell %.2f s, "
                "drift %.1f mm, tremor %.2f mm",
                static_cast<unsigned long long>(o.seed), o.speed_mm_s,
                o.style == SpeedStyle::kConstant ? "constant" : "min-jerk", o.loops, o.radius_mm, o.rate_hz,
                o.time_jitter > 0 ? "jittered" : "equal-time", o.sync_scale, o.sync_rotation_deg,
                o.sync_flip ? " flipped" : "", o.dwell_s, o.left_drift_mm, o.tremor_mm);
  return buf;
}

std::string fixed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// Empty when right: valid demonstrations accepted with every end inside its window (times printed
// from the recording's start), faulty ones rejected naming an expected tasklet.
std::string judge(const Decomposition& d, const SynthDemo& demo, double t_origin) {
  if (!demo.valid) {
    std::string expected;
    for (const std::string& id : demo.expect_reason) expected += (expected.empty() ? "" : " or ") + id;
    if (d.accepted) return "accepted; expected a rejection naming " + expected;
    for (const std::string& id : demo.expect_reason)
      if (d.reason.find("tasklet " + id) != std::string::npos) return {};
    return "rejected without naming " + expected + ": " + d.reason;
  }
  if (!d.accepted) return "rejected: " + d.reason;
  std::string err;
  for (const TruthWindow& w : demo.truth) {
    const PrimitiveSpan* p = nullptr;
    for (const PrimitiveSpan& s : d.primitives)
      if (s.id == w.id) p = &s;
    if (!p) {
      err += (err.empty() ? "" : "; ") + ("no primitive " + w.id.str());
    } else if (p->t1 < w.lo || p->t1 > w.hi) {
      err += (err.empty() ? "" : "; ") + w.id.str() + " ends at " + fixed(p->t1 - t_origin) + " outside [" +
             fixed(w.lo - t_origin) + ", " + fixed(w.hi - t_origin) + "]";
    }
  }
  return err;
}

struct Outcome {
  std::string search, greedy;  // empty: right
};

Outcome learnBoth(const Task& task, const SynthDemo& demo, double t_origin) {
  const PrepareResult pr = prepare(task, demo.recording);
  if (!pr.reason.empty()) {
    Decomposition failed;
    failed.reason = "prepare: " + pr.reason;
    const std::string v = judge(failed, demo, t_origin);
    return {v, v};
  }
  return {judge(decompose(task, pr.prepared), demo, t_origin),
          judge(decomposeGreedy(task, pr.prepared), demo, t_origin)};
}

std::size_t seedsPerRegion() {
  const char* env = std::getenv("ARAMIS_SWEEP_SEEDS");
  if (!env || !*env) return 5;
  const long n = std::strtol(env, nullptr, 10);
  return n > 0 ? static_cast<std::size_t>(n) : 5;
}

void dump(const SynthDemo& demo, const std::string& region, std::uint64_t seed) {
  const char* dir = std::getenv("ARAMIS_SWEEP_DUMP");
  if (!dir || !*dir) return;
  std::string name = region;
  for (char& c : name)
    if (c == '/') c = '_';
  const std::filesystem::path base = std::filesystem::path(dir) / (name + "-" + std::to_string(seed));
  std::filesystem::create_directories(dir);
  io::writeTrajectoryCsv(base.string() + ".csv", demo.recording);
  std::ofstream(base.string() + ".truth.json") << demo.truthJson().dump(2) << "\n";
}

struct Tally {
  int n = 0, search = 0, greedy = 0;
  void add(const Outcome& o) {
    ++n;
    search += o.search.empty();
    greedy += o.greedy.empty();
  }
};

// The valid regions' demonstrations again, by speed profile and row timing (the cross-cut the
// regions leave out).
std::string styleAndRows(const SynthOptions& o) {
  return std::string(o.style == SpeedStyle::kConstant ? "constant" : "min-jerk") + ", " +
         (o.time_jitter > 0 ? "jittered rows" : "equal-time rows");
}

struct Sweep {
  std::vector<Tally> regions;
  std::map<std::string, Tally> by_style;
  std::ostringstream failures;
};

void runRegion(const Task& task, const Region& region, std::size_t r, std::size_t seeds, Sweep& sweep) {
  for (std::size_t s = 0; s < seeds; ++s) {
    const std::uint64_t seed = 17000 + 100 * r + s;
    const SynthOptions o = optionsFor(region, seed, r + s);
    const SynthDemo demo = synthesizeKnotDemo(o);
    const Outcome out = learnBoth(task, demo, o.time_offset_s);
    sweep.regions[r].add(out);
    if (region.fault == Fault::kNone) sweep.by_style[styleAndRows(o)].add(out);
    if (out.search.empty() && out.greedy.empty()) continue;
    sweep.failures << region.name << " " << describe(o)
                   << "\n    search: " << (out.search.empty() ? "right" : out.search)
                   << "\n    greedy: " << (out.greedy.empty() ? "right" : out.greedy) << "\n";
    if (!out.search.empty()) dump(demo, region.name, seed);
  }
}

void printRow(const std::string& name, const Tally& t) {
  std::printf("| %s | %d | %d | %d |\n", name.c_str(), t.n, t.search, t.greedy);
}

TEST(SkillSweep, SearchIsRightAndAtLeastAsGoodAsGreedyInEveryRegion) {
  const Task task = loadTaskNamed("knot-tying");
  const std::vector<Region> all = regions();
  const std::size_t seeds = seedsPerRegion();
  const auto t0 = std::chrono::steady_clock::now();
  Sweep sweep;
  sweep.regions.resize(all.size());
  for (std::size_t r = 0; r < all.size(); ++r) runRegion(task, all[r], r, seeds, sweep);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Tally total;
  std::printf("| region | n | search correct | greedy correct |\n|---|---|---|---|\n");
  for (std::size_t r = 0; r < all.size(); ++r) {
    const Tally& t = sweep.regions[r];
    printRow(all[r].name, t);
    total.n += t.n;
    total.search += t.search;
    total.greedy += t.greedy;
    EXPECT_GE(t.search, t.greedy) << "region " << all[r].name << ": the search is worse than greedy";
  }
  printRow("all", total);
  std::printf("\nvalid regions by profile and rows:\n| profile, rows | n | search correct | greedy correct |\n");
  std::printf("|---|---|---|---|\n");
  for (const auto& [name, t] : sweep.by_style) printRow(name, t);
  std::printf("%d demonstrations in %.1f s wall (%zu seeds per region)\n", total.n, wall, seeds);
  std::cout << "demonstrations not right (region, options, verdicts; times from the recording's start):\n"
            << sweep.failures.str();
  EXPECT_EQ(total.n, static_cast<int>(all.size() * seeds));
  EXPECT_EQ(total.search, total.n) << "the search is not right on every demonstration of the sweep";
}

}  // namespace
}  // namespace aramis::skill
