#pragma once
// Typed access to JSON configuration with messages that say where a value is wrong.
// Every JSON document the project reads goes through parseJson: nesting deeper than kMaxJsonDepth and a key
// that appears twice in one object are refused (docs/formats/json.md), so no reader sees an ambiguous or
// pathological tree. A JsonReader shares the parsed tree; child() and element() copy nothing.
#include <array>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "aramis/io/csv.hpp"
#include "aramis/model/config_error.hpp"

namespace aramis::model {

inline constexpr int kMaxJsonDepth = 64;
inline constexpr double kMaxJsonMagnitude = 1e12;  // |number| read through JsonReader

// Parses JSON text; throws ConfigError naming `context` (a file name) and the byte or key on a syntax error, a
// nesting deeper than kMaxJsonDepth or a duplicate key.
nlohmann::json parseJson(std::istream& in, const std::string& context);
nlohmann::json parseJson(const std::string& text, const std::string& context);

using io::formatRange;  // "VALUE is outside the allowed range [LO, HI]" (aramis/io/csv.hpp)

// A key or id written as a number ("1", "12"): digits only, no sign, space or leading zero; false otherwise.
bool parseCanonicalInt(const std::string& text, int& out);

class JsonReader {
 public:
  // Parses a file; throws ConfigError naming the file and the line on a syntax error.
  static JsonReader fromFile(const std::filesystem::path& file);
  static JsonReader fromText(const std::string& text, const std::string& context);
  JsonReader(nlohmann::json node, std::string context);

  bool has(const std::string& key) const;
  JsonReader child(const std::string& key) const;
  JsonReader element(std::size_t index) const;
  std::size_t size() const;  // array length; throws if not an array
  double number(const std::string& key) const;
  double number(const std::string& key, double fallback) const;
  std::string string(const std::string& key) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  template <std::size_t N>
  std::array<double, N> numbers(const std::string& key) const;
  // The value of an array element that is itself a number.
  double asNumber() const;
  // A number within [lo, hi]; the message names the key, the value and the range.
  double numberIn(const std::string& key, double lo, double hi) const;
  double numberIn(const std::string& key, double fallback, double lo, double hi) const;
  // Integers: a JSON number with no fraction that fits an int (1.5, 1e300 and "1" are refused).
  int integer(const std::string& key) const;
  int integer(const std::string& key, int fallback) const;
  int asInteger() const;
  // true or false, nothing else.
  bool boolean(const std::string& key) const;
  bool boolean(const std::string& key, bool fallback) const;
  bool asBoolean() const;
  bool isObject() const { return node().is_object(); }
  // Fails unless the file's "schema" key names `expected` (e.g. "aramis.robot/1").
  void expectSchema(const std::string& expected) const;
  // [w, x, y, z] of a unit quaternion (length 1 within 1e-3), normalised.
  std::array<double, 4> unitQuaternion(const std::string& key) const;

  [[noreturn]] void fail(const std::string& what) const;
  const std::string& context() const { return context_; }
  const nlohmann::json& raw() const { return node(); }

 private:
  JsonReader(std::shared_ptr<const nlohmann::json> root, const nlohmann::json* node, std::string context);
  const nlohmann::json& node() const { return *node_; }

  std::shared_ptr<const nlohmann::json> root_;  // keeps the tree alive for node_
  const nlohmann::json* node_;
  std::string context_;
};

template <std::size_t N>
std::array<double, N> JsonReader::numbers(const std::string& key) const {
  const JsonReader arr = child(key);
  if (arr.size() != N) arr.fail("expected " + std::to_string(N) + " numbers, found " + std::to_string(arr.size()));
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = arr.element(i).asNumber();
  return out;
}

}  // namespace aramis::model
