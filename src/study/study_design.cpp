#include "aramis/study/study_design.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <sstream>

#include "aramis/model/json_reader.hpp"
#include "aramis/study/measures.hpp"

namespace aramis::study {

namespace {

constexpr double kMaxRuns = 1e6;  // a study's schedule stays a file one can read

// "a, b, c"
std::string joined(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& k : names) {
    if (!list.empty()) list += ", ";
    list += k;
  }
  return list;
}

void onlyKeys(const model::JsonReader& r, const std::vector<std::string>& known) {
  const auto& items = r.raw().items();
  const auto unknown = std::find_if(items.begin(), items.end(), [&](const auto& item) {
    return std::find(known.begin(), known.end(), item.key()) == known.end();
  });
  if (unknown != items.end()) r.fail("unknown key '" + unknown.key() + "' (known: " + joined(known) + ")");
}

// A name as the schedule and MEASURES.csv hold it: non-empty UTF-8 without commas, line breaks, a leading '#'
// or surrounding spaces.
std::string csvName(const model::JsonReader& r) {
  if (!r.raw().is_string()) r.fail("expected a name string");
  const std::string v = r.raw().get<std::string>();
  if (!csvSafeName(v)) r.fail("'" + v + "': a name is " + kCsvNameRule);
  return v;
}

std::vector<std::string> names(const model::JsonReader& list, const char* what, std::size_t at_least) {
  if (!list.raw().is_array()) list.fail(std::string("expected an array of ") + what);
  if (list.size() < at_least) list.fail(std::string("needs at least ") + std::to_string(at_least) + " " + what);
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < list.size(); ++i) {
    out.push_back(csvName(list.element(i)));
    if (!seen.insert(out.back()).second) list.element(i).fail("'" + out.back() + "' is named twice");
  }
  return out;
}

// "subjects": ["s1", ...] or {"count": N, "prefix": "s"} (s1 .. sN).
std::vector<std::string> subjects(const model::JsonReader& r) {
  if (r.raw().is_array()) return names(r, "subjects", 1);
  if (!r.raw().is_object()) r.fail("expected an array of names or {\"count\": N, \"prefix\": \"s\"}");
  onlyKeys(r, {"count", "prefix"});
  const int count = r.integer("count");
  if (count < 1 || count > 10000) r.child("count").fail("must be a whole number 1 .. 10000");
  const std::string prefix = r.string("prefix", "s");
  std::vector<std::string> out;
  for (int i = 1; i <= count; ++i) out.push_back(prefix + std::to_string(i));
  nlohmann::json check = out;
  (void)names(model::JsonReader(check, r.context()), "subjects", 1);  // the prefix makes valid names
  return out;
}

// "conditions": [{"name": ..., "program": {...}}, ...], at least two, names distinct.
std::vector<StudyCondition> conditionList(const model::JsonReader& conditions) {
  if (!conditions.raw().is_array() || conditions.size() < 2)
    conditions.fail("needs an array of at least 2 conditions (the tests compare conditions)");
  std::vector<StudyCondition> out;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < conditions.size(); ++i) {
    const model::JsonReader c = conditions.element(i);
    if (!c.raw().is_object()) c.fail("expected {\"name\": ..., \"program\": {...}}");
    onlyKeys(c, {"name", "program", "comment"});
    StudyCondition sc{csvName(c.child("name")), nlohmann::json::object()};
    if (!seen.insert(sc.name).second) c.child("name").fail("'" + sc.name + "' is named twice");
    if (c.has("program")) {
      if (!c.child("program").isObject()) c.child("program").fail("expected an object of program keys");
      sc.program = c.child("program").raw();
    }
    out.push_back(std::move(sc));
  }
  return out;
}

// The keys of the top-level object `key` in the order the file gives them (nlohmann::json sorts an object's keys;
// the file was read and checked by JsonReader already: depth, duplicates).
std::vector<std::string> keysInFileOrder(const std::filesystem::path& file, const model::JsonReader& object) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  const auto doc = nlohmann::ordered_json::parse(text.str(), nullptr, false);
  std::vector<std::string> keys;
  if (doc.is_object() && doc.contains("groups") && doc.at("groups").is_object())
    for (const auto& item : doc.at("groups").items()) keys.push_back(item.key());
  if (keys.size() == object.raw().size()) return keys;
  keys.clear();  // the file changed under us: sorted, as the tree has them
  for (const auto& item : object.raw().items()) keys.push_back(item.key());
  return keys;
}

using GroupOf = std::map<std::string, std::string>;  // subject -> its group

StudyGroup group(const model::JsonReader& groups, const std::string& name, const std::set<std::string>& subjects,
                 GroupOf& group_of) {
  const model::JsonReader list = groups.child(name);
  if (!csvSafeName(name)) list.fail("'" + name + "': a group's name is " + kCsvNameRule);
  StudyGroup g{name, names(list, "subjects", 1)};
  for (std::size_t i = 0; i < g.subjects.size(); ++i) {
    const std::string& s = g.subjects[i];
    if (!subjects.count(s)) list.element(i).fail("'" + s + "' is not a subject of the study");
    const auto [it, fresh] = group_of.emplace(s, name);
    if (!fresh) list.element(i).fail("'" + s + "' is in group '" + it->second + "' already (one group at most)");
  }
  return g;
}

// "groups": {"novice": ["s1", ...], ...}: each subject of the study in one group at most.
std::vector<StudyGroup> groups(const std::filesystem::path& file, const model::JsonReader& r,
                               const std::vector<std::string>& subjects) {
  if (!r.isObject() || r.raw().empty())
    r.fail("expected an object of subject lists by group name, e.g. {\"novice\": [\"s1\", \"s2\"]}");
  const std::set<std::string> known(subjects.begin(), subjects.end());
  GroupOf group_of;
  std::vector<StudyGroup> out;
  for (const std::string& name : keysInFileOrder(file, r)) out.push_back(group(r, name, known, group_of));
  return out;
}

}  // namespace

StudyDesign loadStudy(const std::filesystem::path& file) {
  const model::JsonReader root = model::JsonReader::fromFile(file);
  root.expectSchema("aramis.study/1");
  onlyKeys(root, {"schema", "name", "comment", "subjects", "tasks", "conditions", "repetitions", "groups"});
  StudyDesign d;
  d.name = root.string("name");
  d.subjects = subjects(root.child("subjects"));
  d.tasks = names(root.child("tasks"), "tasks", 1);
  d.conditions = conditionList(root.child("conditions"));
  if (root.has("groups")) d.groups = groups(file, root.child("groups"), d.subjects);
  d.repetitions = root.integer("repetitions", 1);
  if (d.repetitions < 1 || d.repetitions > 100) root.child("repetitions").fail("must be a whole number 1 .. 100");
  const double runs = static_cast<double>(d.subjects.size()) * static_cast<double>(d.tasks.size()) *
                      static_cast<double>(d.conditions.size()) * d.repetitions;
  if (runs > kMaxRuns)
    root.fail("subjects x tasks x conditions x repetitions is " + std::to_string(static_cast<long long>(runs)) +
              " runs, more than " + std::to_string(static_cast<long long>(kMaxRuns)));
  return d;
}

int williamsRows(int k) { return k % 2 == 0 ? k : 2 * k; }

std::vector<int> williamsRow(int k, int row) {
  // First row 0, 1, k-1, 2, k-2, ...; row r adds r (mod k); for odd k rows k .. 2k-1 are rows 0 .. k-1 reversed.
  std::vector<int> first(static_cast<std::size_t>(k));
  for (int i = 0, lo = 1, hi = k - 1; i < k; ++i)
    first[static_cast<std::size_t>(i)] = i == 0 ? 0 : (i % 2 ? lo++ : hi--);
  const int r = row % williamsRows(k);
  std::vector<int> out(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) out[static_cast<std::size_t>(i)] = (first[static_cast<std::size_t>(i)] + r % k) % k;
  if (r >= k) std::reverse(out.begin(), out.end());
  return out;
}

std::vector<ScheduledRun> schedule(const StudyDesign& design, std::uint64_t seed) {
  const int k = static_cast<int>(design.conditions.size());
  const int rows = williamsRows(k);
  // Row of each subject: a seeded shuffle of 0, 1, ..., rows-1, 0, 1, ... over the subjects, so that every row is
  // used equally often (within one) whatever the number of subjects.
  std::vector<int> row_of(design.subjects.size());
  for (std::size_t i = 0; i < row_of.size(); ++i) row_of[i] = static_cast<int>(i) % rows;
  std::mt19937_64 rng(seed);
  std::shuffle(row_of.begin(), row_of.end(), rng);
  std::vector<ScheduledRun> out;
  const std::size_t tasks = design.tasks.size();
  for (std::size_t s = 0; s < design.subjects.size(); ++s)
    for (std::size_t t = 0; t < tasks; ++t) {
      const std::string& task = design.tasks[(t + static_cast<std::size_t>(row_of[s])) % tasks];
      for (int rep = 1; rep <= design.repetitions; ++rep)
        for (const int c : williamsRow(k, row_of[s] + rep - 1))
          out.push_back({static_cast<int>(out.size()) + 1, design.subjects[s], task,
                         design.conditions[static_cast<std::size_t>(c)].name, rep});
    }
  return out;
}

StudyRun studyRun(const StudyDesign& design, std::uint64_t seed, const ScheduledRun& run) {
  StudyRun r{run, design.name, nlohmann::json::object(), nlohmann::json::object()};
  for (const StudyCondition& c : design.conditions)
    if (c.name == run.condition) r.program_patch = c.program;
  r.tags = {{"study", design.name},        {"seed", seed},     {"run", run.run},
            {"subject", run.subject},      {"task", run.task}, {"condition", run.condition},
            {"repetition", run.repetition}};
  return r;
}

}  // namespace aramis::study
