// Parse-time expansion of `repeat` blocks and labels (docs/formats/task.md "Repeats and
// labels"): the result is an ordinary aramis.task/1 document, checked by parseTask as if it
// had been written out by hand.
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "aramis/model/json_reader.hpp"
#include "aramis/skill/task.hpp"

namespace aramis::skill {

namespace {

using nlohmann::json;

// Where a label lives: the ids of its copies (one when not repeated) and its repeat block.
struct LabelInfo {
  std::vector<std::string> ids;
  bool repeated = false;
};

// The copy of a repeat block a tasklet belongs to (references inside it pick that copy).
struct CopyContext {
  bool inside = false;
  int copy = 0;   // 1-based
  int count = 0;  // copies of the block
};

bool looksLikeId(const std::string& s) { return s.find('.') != std::string::npos; }

void checkLabelName(const model::JsonReader& r, const std::string& label) {
  if (label.empty() || looksLikeId(label) || label.find('#') != std::string::npos)
    r.fail("label '" + label + "' must be a non-empty name without '.' or '#'");
}

class Expander {
 public:
  explicit Expander(const json& doc, const std::string& source) : root_(doc, source), out_(doc) {}

  json run() {
    const model::JsonReader tracks = root_.child("tracks");
    for (std::size_t ti = 0; ti < tracks.size(); ++ti) numberTrack(tracks.element(ti), ti);
    for (std::size_t ti = 0; ti < tracks.size(); ++ti) resolveTrack(ti);
    if (root_.has("relations")) out_["relations"] = expandRelations(root_.child("relations"));
    return out_;
  }

 private:
  struct Placed {
    model::JsonReader where;
    CopyContext ctx;
  };

  // Pass 1: flattens the track's tasklets, numbers them and records the labels.
  void numberTrack(const model::JsonReader& tr, std::size_t ti) {
    if (!tr.raw().is_object() || !tr.has("tasklets") || !tr.has("track")) return;  // parseTask names it
    const model::JsonReader list = tr.child("tasklets");
    if (!list.raw().is_array()) return;
    const int track = tr.integer("track");
    json flat = json::array();
    for (std::size_t k = 0; k < list.size(); ++k) {
      const model::JsonReader item = list.element(k);
      if (item.raw().is_object() && item.has("repeat")) {
        expandBlock(item, track, flat, ti);
      } else {
        add(item, track, flat, ti, {});
      }
    }
    out_["tracks"][ti]["tasklets"] = flat;
  }

  void expandBlock(const model::JsonReader& block, int track, json& flat, std::size_t ti) {
    for (const auto& [key, value] : block.raw().items())
      if (key != "repeat" && key != "tasklets" && key != "doc")
        block.fail("unknown key '" + key + "' in a repeat block (known: repeat, tasklets, doc)");
    const model::JsonReader n = block.child("repeat");
    if (!n.raw().is_number_integer() || n.asInteger() < 1)
      n.fail("expected the number of copies, an integer of at least 1");
    const int count = n.asInteger();
    const model::JsonReader inner = block.child("tasklets");
    if (!inner.raw().is_array() || inner.size() == 0) inner.fail("a repeat block needs a non-empty tasklets array");
    for (int copy = 1; copy <= count; ++copy)
      for (std::size_t k = 0; k < inner.size(); ++k) {
        const model::JsonReader item = inner.element(k);
        if (item.raw().is_object() && item.has("repeat")) item.fail("repeat blocks do not nest");
        if (item.raw().is_object() && item.has("id"))
          item.child("id").fail("tasklets inside a repeat are numbered by the parser: give a \"label\" instead");
        add(item, track, flat, ti, {true, copy, count});
      }
  }

  void add(const model::JsonReader& item, int track, json& flat, std::size_t ti, const CopyContext& ctx) {
    json t = item.raw();
    const std::string id = std::to_string(track) + "." + std::to_string(flat.size() + 1);
    if (t.is_object() && !t.contains("id")) t["id"] = id;
    if (t.is_object() && t.contains("label")) {
      const model::JsonReader l = item.child("label");
      if (!l.raw().is_string()) l.fail("expected a label string");
      const std::string label = l.raw().get<std::string>();
      if (ctx.copy <= 1) checkLabelName(l, label);
      LabelInfo& info = labels_[label];
      if (ctx.copy <= 1 && !info.ids.empty()) l.fail("label '" + label + "' is used twice");
      const auto given = t.find("id");
      info.ids.push_back(given != t.end() && given->is_string() ? given->get<std::string>() : id);
      info.repeated = ctx.inside;
      if (ctx.inside) t["label"] = label + "#" + std::to_string(ctx.copy);
    }
    placed_[ti].push_back({item, ctx});
    flat.push_back(t);
  }

  // Pass 2: the references of every tasklet become ids.
  void resolveTrack(std::size_t ti) {
    const auto it = placed_.find(ti);
    if (it == placed_.end()) return;
    for (std::size_t k = 0; k < it->second.size(); ++k) {
      const Placed& p = it->second[k];
      json& t = out_["tracks"][ti]["tasklets"][k];
      if (!t.is_object()) continue;
      if (t.contains("end") && t["end"].is_object() && t["end"].contains("synced") && t["end"]["synced"].is_string())
        t["end"]["synced"] = resolve(p.where.child("end").child("synced"), t["end"]["synced"], p.ctx);
      if (t.contains("partner") && t["partner"].is_string())
        t["partner"] = resolve(p.where.child("partner"), t["partner"], p.ctx);
    }
  }

  // An id stays; LABEL#K is that copy; LABEL is the label's only tasklet, or its copy in
  // the same repetition when both are repeated the same number of times.
  std::string resolve(const model::JsonReader& r, const std::string& ref, const CopyContext& ctx) const {
    if (looksLikeId(ref)) return ref;
    const auto [label, copy] = split(r, ref);
    const LabelInfo& info = lookup(r, label);
    if (copy) {
      if (!info.repeated || *copy < 1 || *copy > static_cast<int>(info.ids.size()))
        r.fail("'" + ref + "': label '" + label + "' has " + std::to_string(info.ids.size()) + " cop" +
               (info.ids.size() == 1 ? "y" : "ies") + (info.repeated ? "" : " (it is not repeated)"));
      return info.ids[static_cast<std::size_t>(*copy - 1)];
    }
    if (!info.repeated) return info.ids.front();
    if (!ctx.inside)
      r.fail("label '" + label + "' is repeated " + std::to_string(info.ids.size()) + " times: name the copy as " +
             label + "#K");
    if (ctx.count != static_cast<int>(info.ids.size()))
      r.fail("label '" + label + "' is repeated " + std::to_string(info.ids.size()) +
             " times, this tasklet's repeat block " + std::to_string(ctx.count) + " times: name the copy as " + label +
             "#K");
    return info.ids[static_cast<std::size_t>(ctx.copy - 1)];
  }

  std::pair<std::string, std::optional<int>> split(const model::JsonReader& r, const std::string& ref) const {
    const auto hash = ref.find('#');
    if (hash == std::string::npos) return {ref, std::nullopt};
    int k = 0;
    if (!model::parseCanonicalInt(ref.substr(hash + 1), k)) r.fail("'" + ref + "' is not LABEL#COPY (e.g. \"loop#2\")");
    return {ref.substr(0, hash), k};
  }

  const LabelInfo& lookup(const model::JsonReader& r, const std::string& label) const {
    const auto it = labels_.find(label);
    if (it == labels_.end()) r.fail("unknown tasklet or label '" + label + "' (ids are TRACK.INDEX, e.g. \"1.3\")");
    return it->second;
  }

  // How many copies a relation side stands for: 0 for one tasklet, N for a repeated label.
  std::size_t copiesOf(const model::JsonReader& r, const json& side) const {
    if (!side.is_string()) return 0;
    const std::string ref = side.get<std::string>();
    if (looksLikeId(ref) || ref.find('#') != std::string::npos) return 0;
    const LabelInfo& info = lookup(r, ref);
    return info.repeated ? info.ids.size() : 0;
  }

  json expandRelations(const model::JsonReader& rels) const {
    if (!rels.raw().is_array()) return rels.raw();
    json out = json::array();
    for (std::size_t i = 0; i < rels.size(); ++i) {
      const model::JsonReader r = rels.element(i);
      const json& raw = r.raw();
      if (!raw.is_array() || raw.size() != 3 || !raw[0].is_string() || !raw[2].is_string()) {
        out.push_back(raw);  // parseTask refuses it with its own message
        continue;
      }
      const std::size_t na = copiesOf(r.element(0), raw[0]), nb = copiesOf(r.element(2), raw[2]);
      if (na && nb && na != nb)
        r.fail("relation between labels repeated " + std::to_string(na) + " and " + std::to_string(nb) + " times");
      const std::size_t n = std::max<std::size_t>({na, nb, 1});
      for (std::size_t k = 1; k <= n; ++k) {
        const CopyContext ctx{n > 1 || na || nb, static_cast<int>(k), static_cast<int>(n)};
        auto side = [&](std::size_t pos, std::size_t copies) {
          const CopyContext c = copies ? ctx : CopyContext{};
          return json(resolve(r.element(pos), raw[pos].get<std::string>(), c));
        };
        out.push_back(json::array({side(0, na), raw[1], side(2, nb)}));
      }
    }
    return out;
  }

  model::JsonReader root_;
  json out_;
  std::map<std::string, LabelInfo> labels_;
  std::map<std::size_t, std::vector<Placed>> placed_;
};

bool needsExpansion(const json& doc) {
  if (!doc.is_object() || !doc.contains("tracks") || !doc["tracks"].is_array()) return false;
  for (const json& tr : doc["tracks"]) {
    if (!tr.is_object() || !tr.contains("tasklets") || !tr["tasklets"].is_array()) continue;
    for (const json& t : tr["tasklets"])
      if (t.is_object() && (t.contains("repeat") || t.contains("label") || !t.contains("id"))) return true;
  }
  return false;
}

}  // namespace

json expandTask(const json& doc, const std::string& source) {
  if (!needsExpansion(doc)) return doc;
  return Expander(doc, source).run();
}

}  // namespace aramis::skill
