#include "aramis/model/json_reader.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "aramis/io/csv.hpp"

#ifndef ARAMIS_SOURCE_DATA_DIR
#define ARAMIS_SOURCE_DATA_DIR ""
#endif
#ifndef ARAMIS_BUILD_DIR
#define ARAMIS_BUILD_DIR ""
#endif
#ifndef ARAMIS_INSTALL_DATA_DIR
#define ARAMIS_INSTALL_DATA_DIR ""
#endif

namespace aramis::model {

namespace {

bool hasModels(const std::filesystem::path& dir) {
  std::error_code ec;
  return !dir.empty() && std::filesystem::is_directory(dir / "models", ec);
}

bool isBelow(const std::filesystem::path& file, const std::filesystem::path& dir) {
  if (dir.empty()) return false;
  const auto rel = file.lexically_relative(dir);
  return !rel.empty() && *rel.begin() != "..";
}

}  // namespace

// docs/architecture.md "Data files and the data directory": a binary of the build tree reads the source tree; an
// installed one its prefix's share/aramis (relocatable), then the configured install location.
std::filesystem::path dataDir() {
  if (const char* env = std::getenv("ARAMIS_DATA_DIR"); env && *env) return env;
  const std::filesystem::path source = ARAMIS_SOURCE_DATA_DIR;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec && isBelow(exe, ARAMIS_BUILD_DIR) && hasModels(source)) return source;
  const auto beside = ec ? std::filesystem::path{} : exe.parent_path().parent_path() / "share" / "aramis";
  for (const std::filesystem::path& dir : {beside, std::filesystem::path{ARAMIS_INSTALL_DATA_DIR}, source})
    if (hasModels(dir)) return dir;
  return beside.empty() ? std::filesystem::path{"."} : beside;
}

std::filesystem::path resolveModel(const std::string& kind, const std::string& name_or_path) {
  const std::filesystem::path direct = name_or_path;
  if (name_or_path.find('/') != std::string::npos || direct.extension() == ".json") {
    if (!std::filesystem::exists(direct)) throw ConfigError(kind + " file '" + name_or_path + "' does not exist");
    return direct;
  }
  const auto shipped = dataDir() / "models" / kind / (name_or_path + ".json");
  if (!std::filesystem::exists(shipped))
    throw ConfigError("unknown " + kind + " '" + name_or_path + "' (looked for " + shipped.string() + ")");
  return shipped;
}

namespace {

// Watches the parser's events: refuses nesting beyond kMaxJsonDepth and a key seen twice in one object, naming
// the path to it ("tracks.1.tasklets[]").
class ParseGuard {
 public:
  explicit ParseGuard(const std::string& context) : context_(context) {}

  bool onEvent(int depth, nlohmann::json::parse_event_t event, const nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        if (depth >= kMaxJsonDepth)
          throw ConfigError(context_ + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels at " +
                            path());
        frames_.push_back(Frame{event == Event::object_start, {}, {}});
        break;
      case Event::object_end:
      case Event::array_end:
        if (!frames_.empty()) frames_.pop_back();
        break;
      case Event::key: onKey(parsed.get<std::string>()); break;
      case Event::value: break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object = false;
    std::set<std::string> keys;
    std::string last_key;
  };

  void onKey(const std::string& key) {
    if (frames_.empty()) return;
    Frame& f = frames_.back();
    if (!f.keys.insert(key).second) {
      f.last_key = key;
      throw ConfigError(context_ + ": key '" + path() + "' appears twice (duplicate keys are refused)");
    }
    f.last_key = key;
  }

  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      if (!f.object) {
        p += "[]";
      } else if (!f.last_key.empty()) {
        p += (p.empty() ? "" : ".") + f.last_key;
      }
    }
    return p.empty() ? "top level" : p;
  }

  std::string context_;
  std::vector<Frame> frames_;
};

template <typename Input>
nlohmann::json parseGuarded(Input&& input, const std::string& context) {
  ParseGuard guard(context);
  const nlohmann::json::parser_callback_t callback = [&guard](int depth, nlohmann::json::parse_event_t event,
                                                              nlohmann::json& parsed) {
    return guard.onEvent(depth, event, parsed);
  };
  try {
    return nlohmann::json::parse(std::forward<Input>(input), callback);
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(context + ": JSON syntax error: " + e.what());
  }
}

std::string describe(const nlohmann::json& node) {
  if (node.is_structured()) return std::string("an ") + node.type_name();
  std::string text = node.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return std::string(node.type_name()) + " " + text;
}

}  // namespace

bool parseCanonicalInt(const std::string& text, int& out) {
  if (text.empty() || text.size() > 9 || (text.size() > 1 && text[0] == '0')) return false;
  int v = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  out = v;
  return true;
}

nlohmann::json parseJson(std::istream& in, const std::string& context) {
  nlohmann::json doc = parseGuarded(in, context);
  if (in.bad()) throw ConfigError(context + ": read error");
  return doc;
}

nlohmann::json parseJson(const std::string& text, const std::string& context) { return parseGuarded(text, context); }

JsonReader JsonReader::fromFile(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw ConfigError(file.string() + ": is a directory, not a JSON file");
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot open file");
  return JsonReader(parseJson(in, file.string()), file.string());
}

JsonReader JsonReader::fromText(const std::string& text, const std::string& context) {
  return JsonReader(parseJson(text, context), context);
}

JsonReader::JsonReader(nlohmann::json node, std::string context)
    : root_(std::make_shared<const nlohmann::json>(std::move(node))),
      node_(root_.get()),
      context_(std::move(context)) {}

JsonReader::JsonReader(std::shared_ptr<const nlohmann::json> root, const nlohmann::json* node, std::string context)
    : root_(std::move(root)), node_(node), context_(std::move(context)) {}

void JsonReader::fail(const std::string& what) const { throw ConfigError(context_ + ": " + what); }

bool JsonReader::has(const std::string& key) const { return node().is_object() && node().contains(key); }

JsonReader JsonReader::child(const std::string& key) const {
  if (!node().is_object()) fail("expected an object, found " + describe(node()));
  const auto it = node().find(key);
  if (it == node().end()) fail("missing key '" + key + "'");
  return JsonReader(root_, &*it, context_ + "." + key);
}

JsonReader JsonReader::element(std::size_t index) const {
  if (!node().is_array() || index >= node().size()) fail("no element " + std::to_string(index));
  return JsonReader(root_, &node()[index], context_ + "[" + std::to_string(index) + "]");
}

std::size_t JsonReader::size() const {
  if (!node().is_array()) fail("expected an array");
  return node().size();
}

double JsonReader::asNumber() const {
  if (!node().is_number()) fail("expected a number, found " + describe(node()));
  const double v = node().get<double>();
  if (!std::isfinite(v)) fail("number is not finite");
  // No quantity in a configuration file comes near 1e12 (mm, s, rad, N, counts); a larger value is a typo or an
  // attack, and products of such values overflow to inf downstream.
  if (std::abs(v) > kMaxJsonMagnitude) fail(formatRange(v, -kMaxJsonMagnitude, kMaxJsonMagnitude));
  return v;
}

double JsonReader::number(const std::string& key) const { return child(key).asNumber(); }

double JsonReader::numberIn(const std::string& key, double lo, double hi) const {
  const JsonReader c = child(key);
  const double v = c.asNumber();
  if (!(v >= lo && v <= hi)) c.fail(formatRange(v, lo, hi));
  return v;
}

double JsonReader::numberIn(const std::string& key, double fallback, double lo, double hi) const {
  return has(key) ? numberIn(key, lo, hi) : fallback;
}

int JsonReader::asInteger() const {
  const double v = asNumber();
  if (v != std::floor(v) || v < static_cast<double>(std::numeric_limits<int>::min()) ||
      v > static_cast<double>(std::numeric_limits<int>::max()))
    fail("expected a whole number, found " + describe(node()));
  return static_cast<int>(v);
}

int JsonReader::integer(const std::string& key) const { return child(key).asInteger(); }

int JsonReader::integer(const std::string& key, int fallback) const { return has(key) ? integer(key) : fallback; }

bool JsonReader::asBoolean() const {
  if (!node().is_boolean()) fail("expected true or false, found " + describe(node()));
  return node().get<bool>();
}

bool JsonReader::boolean(const std::string& key) const { return child(key).asBoolean(); }

bool JsonReader::boolean(const std::string& key, bool fallback) const { return has(key) ? boolean(key) : fallback; }

double JsonReader::number(const std::string& key, double fallback) const { return has(key) ? number(key) : fallback; }

std::string JsonReader::string(const std::string& key) const {
  const JsonReader c = child(key);
  if (!c.node().is_string()) c.fail("expected a string");
  return c.node().get<std::string>();
}

std::string JsonReader::string(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

void JsonReader::expectSchema(const std::string& expected) const {
  if (string("schema") != expected) child("schema").fail("expected '" + expected + "'");
}

std::array<double, 4> JsonReader::unitQuaternion(const std::string& key) const {
  std::array<double, 4> q = numbers<4>(key);
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::abs(norm - 1.0) > 1e-3) child(key).fail("not a unit quaternion (length " + std::to_string(norm) + ")");
  for (double& c : q) c /= norm;
  return q;
}

}  // namespace aramis::model
