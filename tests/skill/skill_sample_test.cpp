// Learning on demonstrations nobody here made: the independent generator's sample
// (tests/data/knot-demos-sample, README there). Each demonstration is judged against its
// own truth file with this file's code: a valid one must be accepted with every tasklet end
// inside its window, a faulty one rejected with a reason naming the tasklet. The same is
// asked under other readings of the ambiguous thresholds (cluster radius and reference,
// window length) and of the recording (slower and faster hands, 30 Hz, equal-time rows), and
// the thesis' greedy scan is measured beside the search.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "aramis/io/trajectory_csv.hpp"
#include "aramis/skill/decomposition.hpp"
#include "aramis/skill/learner.hpp"
#include "aramis/skill/task.hpp"
#include "cli_runner.hpp"

namespace aramis::skill {
namespace {

namespace fs = std::filesystem;

const fs::path kSample = ARAMIS_KNOT_SAMPLE_DIR;                    // decompressed CSVs (build tree)
const fs::path kTruth = ARAMIS_TEST_DATA_DIR "/knot-demos-sample";  // truth and scenes

struct Window {
  double lo = 0.0, hi = 0.0;
};

// One demonstration of the sample and what its truth file says.
struct SampleDemo {
  std::string name;                            // e.g. demo00_valid
  std::string variant;                         // valid, nograsp, helix, truncated, hesitate, toggle23
  std::map<int, std::vector<Window>> windows;  // per track, per tasklet index - 1
  bool valid() const { return variant == "valid" || variant == "hesitate" || variant == "toggle23"; }
  // The tasklet a rejection must name (empty: any tasklet).
  std::string rejectedTasklet() const {
    if (variant == "nograsp") return "2.3";
    if (variant == "helix") return "1.3";
    return {};
  }
};

SampleDemo readTruth(const std::string& name) {
  std::ifstream in(kTruth / (name + ".truth.json"));
  const auto j = nlohmann::json::parse(in);
  SampleDemo d{name, j.at("variant").get<std::string>(), {}};
  for (const auto& [track, list] : j.at("tracks").items())
    for (const auto& w : list) d.windows[std::stoi(track)].push_back({w.at("t1_lo"), w.at("t1_hi")});
  return d;
}

std::vector<SampleDemo> sample() {
  std::vector<SampleDemo> out;
  for (const auto& e : fs::directory_iterator(kTruth)) {
    const std::string f = e.path().filename().string();
    const auto pos = f.find(".truth.json");
    if (pos != std::string::npos) out.push_back(readTruth(f.substr(0, pos)));
  }
  std::sort(out.begin(), out.end(), [](const SampleDemo& a, const SampleDemo& b) { return a.name < b.name; });
  return out;
}

// Empty when the decomposition is right for the demonstration, else what is wrong.
std::string judge(const SampleDemo& d, const Decomposition& dec) {
  if (!d.valid()) {
    if (dec.accepted) return "accepted, but it is " + d.variant;
    const std::string want = d.rejectedTasklet();
    if (dec.reason.find("tasklet " + want) == std::string::npos)
      return "rejected without naming tasklet " + want + ": " + dec.reason;
    return {};
  }
  if (!dec.accepted) return "rejected: " + dec.reason;
  std::string wrong;
  std::size_t ends = 0;
  for (const PrimitiveSpan& p : dec.primitives) {
    const auto it = d.windows.find(p.id.track);
    if (it == d.windows.end()) continue;
    const Window w = it->second.at(static_cast<std::size_t>(p.id.index - 1));
    ++ends;
    if (p.t1 < w.lo - 1e-6 || p.t1 > w.hi + 1e-6)
      wrong += p.id.str() + " ends at " + std::to_string(p.t1) + " outside [" + std::to_string(w.lo) + ", " +
               std::to_string(w.hi) + "]; ";
  }
  std::size_t expected = 0;
  for (const auto& [track, list] : d.windows) expected += list.size();
  if (ends != expected) wrong += std::to_string(ends) + " ends for " + std::to_string(expected) + " windows";
  return wrong;
}

io::Recording load(const SampleDemo& d) { return io::readTrajectoryCsv(kSample / (d.name + ".csv")); }

Decomposition searchOf(const Task& task, const io::Recording& r) {
  const LearnOutcome o = learnDemonstration(task, r);
  if (o.accepted || !o.prepared_ok) {
    Decomposition d = o.decomposition;
    if (!o.prepared_ok) d.reason = o.reason;
    return d;
  }
  return o.decomposition;
}

Decomposition greedyOf(const Task& task, const io::Recording& r) {
  const PrepareResult p = prepare(task, r);
  if (!p.reason.empty()) return Decomposition{false, p.reason, {}, 0, {}};
  return decomposeGreedy(task, p.prepared);
}

// A changed recording and its truth (time scaled about the first sample).
struct Reading {
  std::string name;
  std::function<io::Recording(const io::Recording&)> recording;
  double time_scale = 1.0;
};

double firstTime(const io::Recording& r) {
  double t = 1e300;
  for (const auto& [track, s] : r.tracks) t = std::min(t, s.front().t);
  return t;
}

io::Recording scaled(const io::Recording& r, double k) {
  io::Recording out = r;
  const double t0 = firstTime(r);
  for (auto& [track, s] : out.tracks)
    for (auto& x : s) x.t = t0 + k * (x.t - t0);
  return out;
}

// Every track sampled at `hz` on one common clock (equal-time rows), by the sample nearest in time.
io::Recording resampled(const io::Recording& r, double hz) {
  io::Recording out;
  const double t0 = firstTime(r);
  for (const auto& [track, s] : r.tracks) {
    std::size_t i = 0;
    for (double t = t0; t <= s.back().t; t += 1.0 / hz) {
      while (i + 1 < s.size() && std::abs(s[i + 1].t - t) <= std::abs(s[i].t - t)) ++i;
      if (out.tracks[track].empty() || s[i].t > out.tracks[track].back().t) {
        io::TrajectorySample x = s[i];
        x.t = t;
        out.tracks[track].push_back(x);
      }
    }
  }
  return out;
}

SampleDemo scaledTruth(const SampleDemo& d, const io::Recording& r, double k) {
  SampleDemo out = d;
  const double t0 = firstTime(r);
  for (auto& [track, list] : out.windows)
    for (Window& w : list) w = {t0 + k * (w.lo - t0), t0 + k * (w.hi - t0)};
  return out;
}

TEST(SkillSample, EveryDemonstrationThroughTheCliIsSegmentedOrRejectedRight) {
  const auto demos = sample();
  ASSERT_EQ(demos.size(), 10U);
  const fs::path db = fs::temp_directory_path() / ("aramis_sample_" + std::to_string(getpid()) + ".sqlite");
  for (const SampleDemo& d : demos) {
    fs::remove(db);
    const auto r = test::runCli("skill learn --task knot-tying --demo " + (kSample / (d.name + ".csv")).string() +
                                " --db sqlite:" + db.string());
    SCOPED_TRACE(d.name + ": " + r.out);
    const auto j = nlohmann::json::parse(r.out);
    Decomposition dec;
    dec.accepted = j.at("accepted").get<bool>();
    EXPECT_EQ(r.code, dec.accepted ? 0 : 3);
    if (!dec.accepted) dec.reason = j.at("reason").get<std::string>();
    if (dec.accepted)
      for (const auto& p : j.at("primitives")) {
        PrimitiveSpan span;
        span.id = {p.at("track").get<int>(), p.at("index").get<int>()};
        span.t0 = p.at("t0").get<double>();
        span.t1 = p.at("t1").get<double>();
        dec.primitives.push_back(span);
      }
    EXPECT_EQ(judge(d, dec), "");
  }
  fs::remove(db);
}

// The threshold readings the task language leaves open: the result must not hinge on them.
TEST(SkillSample, TheResultDoesNotHingeOnTheClusterReadings) {
  const auto demos = sample();
  std::vector<std::pair<std::string, std::function<void(Thresholds&)>>> readings = {
      {"radius round the window's first sample",
       [](Thresholds& t) { t.cluster_reference = ClusterReference::kFirstSample; }},
      {"radius 1.0 mm", [](Thresholds& t) { t.cluster_radius_mm = 1.0; }},
      {"radius 2.5 mm", [](Thresholds& t) { t.cluster_radius_mm = 2.5; }},
      {"window 0.15 s", [](Thresholds& t) { t.cluster_min_s = 0.15; }},
      {"window 0.3 s", [](Thresholds& t) { t.cluster_min_s = 0.3; }},
      {"low-pass sigma 40 ms", [](Thresholds& t) { t.tremor_sigma_s = 0.04; }},
  };
  for (const auto& [what, change] : readings) {
    Task task = loadTaskNamed("knot-tying");
    change(task.thresholds);
    for (const SampleDemo& d : demos) EXPECT_EQ(judge(d, searchOf(task, load(d))), "") << d.name << ", " << what;
  }
}

// Slower and faster hands (1.3 at 7-35 mm/s), 30 Hz and 1 kHz on one clock: the same ends.
TEST(SkillSample, SpeedsAndRatesAUserProducesAreSegmentedAsTheOriginal) {
  const Task task = loadTaskNamed("knot-tying");
  const std::vector<Reading> readings = {
      {"0.7 x the time (faster)", [](const io::Recording& r) { return scaled(r, 0.7); }, 0.7},
      {"2 x the time (slower)", [](const io::Recording& r) { return scaled(r, 2.0); }, 2.0},
      {"30 Hz, equal-time rows", [](const io::Recording& r) { return resampled(r, 30.0); }, 1.0},
      {"1 kHz, equal-time rows", [](const io::Recording& r) { return resampled(r, 1000.0); }, 1.0},
      {"1.6 x the time at 30 Hz", [](const io::Recording& r) { return resampled(scaled(r, 1.6), 30.0); }, 1.6},
  };
  for (const SampleDemo& d : sample()) {
    const io::Recording original = load(d);
    for (const Reading& how : readings) {
      const SampleDemo truth = scaledTruth(d, original, how.time_scale);
      // At 30 Hz a grip change is seen up to half a period (17 ms) off; its windows are 60 ms wide.
      EXPECT_EQ(judge(truth, searchOf(task, how.recording(original))), "") << d.name << ", " << how.name;
    }
  }
}

// The thesis' greedy scan on the same demonstrations, reported beside the search; the
// search must be right wherever the scan is.
TEST(SkillSample, TheSearchIsAtLeastAsGoodAsTheGreedyScan) {
  const Task task = loadTaskNamed("knot-tying");
  int search = 0, greedy = 0;
  for (const SampleDemo& d : sample()) {
    const io::Recording r = load(d);
    const bool s = judge(d, searchOf(task, r)).empty();
    const bool g = judge(d, greedyOf(task, r)).empty();
    search += s;
    greedy += g;
    EXPECT_TRUE(s || !g) << d.name << ": the greedy scan is right and the search is not";
  }
  std::printf("independent sample: search %d of 10 right, greedy scan %d of 10\n", search, greedy);
  EXPECT_EQ(search, 10);
}

}  // namespace
}  // namespace aramis::skill
