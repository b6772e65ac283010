// The "apply" keys of a task file (docs/formats/task.md): instantiation settings and programmed tasklets.
#include <set>

#include "aramis/model/config_error.hpp"
#include "aramis/model/json_reader.hpp"
#include "aramis/skill/instantiation.hpp"

namespace aramis::skill {

namespace {

void onlyKeys(const model::JsonReader& r, const std::set<std::string>& known) {
  if (!r.raw().is_object()) r.fail("expected an object");
  for (const auto& [key, value] : r.raw().items())
    if (!known.count(key)) r.fail("unknown key '" + key + "'");
}

TaskletRef refOf(const model::JsonReader& r) {
  if (!r.raw().is_string()) r.fail("expected a tasklet id \"TRACK.INDEX\"");
  const std::string s = r.raw().get<std::string>();
  const auto dot = s.find('.');
  int track = 0;
  int index = 0;
  if (dot == std::string::npos || !model::parseCanonicalInt(s.substr(0, dot), track) ||
      !model::parseCanonicalInt(s.substr(dot + 1), index))
    r.fail("expected a tasklet id \"TRACK.INDEX\", got '" + s + "'");
  return {track, index};
}

ProgrammedSettings parseProgrammed(const model::JsonReader& r, const Task& task) {
  onlyKeys(r, {"duration_s", "pull_mm", "away_from", "target_end_of", "offset_mm", "speed_mm_s", "withdraw_mm"});
  ProgrammedSettings p;
  // Ranges (docs/formats/task.md): a programmed motion of a surgical task lasts at most minutes and moves at
  // most centimetres; slower or longer would be sampled every controller cycle without end.
  p.duration_s = r.numberIn("duration_s", p.duration_s, 0.01, 600.0);
  p.pull_mm = r.numberIn("pull_mm", p.pull_mm, 0.0, 200.0);
  p.speed_mm_s = r.numberIn("speed_mm_s", p.speed_mm_s, 0.1, 1000.0);
  p.withdraw_mm = r.number("withdraw_mm", p.withdraw_mm);
  if (p.withdraw_mm < 0.0 || p.withdraw_mm > 50.0) r.child("withdraw_mm").fail("must lie in 0..50");
  if (r.has("away_from")) {
    p.away_from_track = r.integer("away_from");
    if (!task.track(p.away_from_track)) r.child("away_from").fail("unknown track " + std::to_string(p.away_from_track));
  }
  if (r.has("target_end_of")) {
    p.target_end = refOf(r.child("target_end_of"));
    if (!task.tasklet(*p.target_end)) r.child("target_end_of").fail("unknown tasklet " + p.target_end->str());
  }
  if (r.has("offset_mm")) {
    const auto o = r.numbers<3>("offset_mm");
    p.offset_mm = Eigen::Vector3d(o[0], o[1], o[2]);
    if (!(p.offset_mm.norm() <= 200.0)) r.child("offset_mm").fail("must be at most 200 mm long");
  }
  return p;
}

// 1 to 8 clearances (cells, 0..8): the fluid's detours round obstacles, tried in this order.
std::vector<double> detourClearances(const model::JsonReader& r) {
  if (!r.raw().is_array() || r.size() < 1 || r.size() > 8) r.fail("must be an array of 1 to 8 numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double c = r.element(i).asNumber();
    if (c < 0.0 || c > 8.0) r.element(i).fail("must be within 0..8 cells");
    out.push_back(c);
  }
  return out;
}

void parseTop(const model::JsonReader& r, InstantiationSettings& s) {
  onlyKeys(r, {"cells",
               "sub",
               "grid_margin_mm",
               "obstacle_clearance_mm",
               "fluid_speed_cells_s",
               "link_speed_mm_s",
               "link_tolerance_mm",
               "elongation",
               "cycle_s",
               "instrument_contacts",
               "threads",
               "max_postures_tried",
               "max_slowdown",
               "slowdown_margin",
               "link_detour_mm",
               "link_detour_clearance_mm",
               "sync_retract_mm",
               "detour_clearances_cells",
               "planning",
               "comment"});
  s.cells = r.integer("cells", s.cells);
  if (s.cells < 8 || s.cells > 512) r.child("cells").fail("must be within 8..512");
  s.sub = r.integer("sub", s.sub);
  if (s.sub < 1 || s.cells * s.sub > 4096) r.child("sub").fail("must be at least 1 and cells * sub <= 4096");
  s.grid_margin_mm = r.numberIn("grid_margin_mm", s.grid_margin_mm, 0.1, 200.0);
  s.obstacle_clearance_mm = r.numberIn("obstacle_clearance_mm", s.obstacle_clearance_mm, 0.0, 50.0);
  s.fluid_speed_cells_s = r.numberIn("fluid_speed_cells_s", s.fluid_speed_cells_s, 0.1, 1000.0);
  s.link_speed_mm_s = r.numberIn("link_speed_mm_s", s.link_speed_mm_s, 0.1, 1000.0);
  s.link_tolerance_mm = r.numberIn("link_tolerance_mm", s.link_tolerance_mm, 1e-3, 10.0);
  s.elongation = r.number("elongation", s.elongation);
  if (s.elongation < 0.0 || s.elongation > 2.0) r.child("elongation").fail("must be within 0..2");
  s.cycle_s = r.number("cycle_s", s.cycle_s);
  if (s.cycle_s < 0.0 || s.cycle_s > 0.0071) r.child("cycle_s").fail("must be within 0..0.0071 s (0: the robot cycle)");
  s.instrument_contacts = r.boolean("instrument_contacts", s.instrument_contacts);
  s.threads = r.integer("threads", s.threads);
  if (s.threads < 0 || s.threads > 64) r.child("threads").fail("must be within 0..64 (0: one per core)");
  s.max_postures_tried = r.integer("max_postures_tried", s.max_postures_tried);
  if (s.max_postures_tried < 1 || s.max_postures_tried > 64) r.child("max_postures_tried").fail("must be within 1..64");
  s.max_slowdown = r.number("max_slowdown", s.max_slowdown);
  if (s.max_slowdown < 1.0 || s.max_slowdown > 100.0) r.child("max_slowdown").fail("must be within 1..100");
  s.slowdown_margin = r.number("slowdown_margin", s.slowdown_margin);
  if (s.slowdown_margin < 0.0 || s.slowdown_margin > 1.0) r.child("slowdown_margin").fail("must be within 0..1");
  s.link_detour_mm = r.number("link_detour_mm", s.link_detour_mm);
  if (s.link_detour_mm < 0.0 || s.link_detour_mm > 100.0) r.child("link_detour_mm").fail("must be within 0..100");
  s.link_detour_clearance_mm = r.number("link_detour_clearance_mm", s.link_detour_clearance_mm);
  if (s.link_detour_clearance_mm < 0.0 || s.link_detour_clearance_mm > 20.0)
    r.child("link_detour_clearance_mm").fail("must be within 0..20");
  s.sync_retract_mm = r.number("sync_retract_mm", s.sync_retract_mm);
  if (s.sync_retract_mm < 0.0 || s.sync_retract_mm > 30.0) r.child("sync_retract_mm").fail("must be within 0..30");
  s.planning = r.string("planning", s.planning);
  if (r.has("detour_clearances_cells"))
    s.detour_clearances_cells = detourClearances(r.child("detour_clearances_cells"));
}

}  // namespace

InstantiationSettings parseInstantiationSettings(const nlohmann::json& doc, const std::string& source) {
  const Task task = parseTask(doc, source);
  const model::JsonReader root(doc, source);
  InstantiationSettings s;
  if (root.has("apply")) parseTop(root.child("apply"), s);
  const model::JsonReader tracks = root.child("tracks");
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const model::JsonReader list = tracks.element(i).child("tasklets");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const model::JsonReader t = list.element(k);
      if (!t.has("apply")) continue;
      s.programmed[t.string("id")] = parseProgrammed(t.child("apply"), task);
    }
  }
  return s;
}

InstantiationSettings loadInstantiationSettings(const Task& task) {
  const model::JsonReader r = model::JsonReader::fromFile(task.source);
  return parseInstantiationSettings(r.raw(), task.source);
}

}  // namespace aramis::skill
