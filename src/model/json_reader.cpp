#include "aramis/model/json_reader.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#ifndef ARAMIS_SOURCE_DATA_DIR
#define ARAMIS_SOURCE_DATA_DIR ""
#endif

namespace aramis {

std::filesystem::path dataDir() {
  if (const char* env = std::getenv("ARAMIS_DATA_DIR"); env && *env) return env;
  const std::filesystem::path source = ARAMIS_SOURCE_DATA_DIR;
  if (!source.empty() && std::filesystem::exists(source / "models")) return source;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) return exe.parent_path().parent_path() / "share" / "aramis";
  return ".";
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

JsonReader JsonReader::fromFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot open file");
  try {
    return JsonReader(nlohmann::json::parse(in), file.string());
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError(file.string() + ": JSON syntax error: " + e.what());
  }
}

JsonReader::JsonReader(const nlohmann::json& node, std::string context) : node_(node), context_(std::move(context)) {}

void JsonReader::fail(const std::string& what) const { throw ConfigError(context_ + ": " + what); }

bool JsonReader::has(const std::string& key) const { return node_.is_object() && node_.contains(key); }

JsonReader JsonReader::child(const std::string& key) const {
  if (!node_.is_object()) fail("expected an object");
  if (!node_.contains(key)) fail("missing key '" + key + "'");
  return JsonReader(node_.at(key), context_ + "." + key);
}

JsonReader JsonReader::element(std::size_t index) const {
  if (!node_.is_array() || index >= node_.size()) fail("no element " + std::to_string(index));
  return JsonReader(node_.at(index), context_ + "[" + std::to_string(index) + "]");
}

std::size_t JsonReader::size() const {
  if (!node_.is_array()) fail("expected an array");
  return node_.size();
}

double JsonReader::asNumber() const {
  if (!node_.is_number()) fail("expected a number, found " + std::string(node_.type_name()));
  const double v = node_.get<double>();
  if (!std::isfinite(v)) fail("number is not finite");
  return v;
}

double JsonReader::number(const std::string& key) const { return child(key).asNumber(); }

double JsonReader::number(const std::string& key, double fallback) const { return has(key) ? number(key) : fallback; }

std::string JsonReader::string(const std::string& key) const {
  const JsonReader c = child(key);
  if (!c.node_.is_string()) c.fail("expected a string");
  return c.node_.get<std::string>();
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

}  // namespace aramis
