#pragma once
// Typed access to JSON configuration with messages that say where a value is wrong.
#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "aramis/model/config_error.hpp"

namespace aramis {

class JsonReader {
 public:
  // Parses a file; throws ConfigError naming the file and the line on a syntax error.
  static JsonReader fromFile(const std::filesystem::path& file);
  JsonReader(const nlohmann::json& node, std::string context);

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
  // Fails unless the file's "schema" key names `expected` (e.g. "aramis.robot/1").
  void expectSchema(const std::string& expected) const;
  // [w, x, y, z] of a unit quaternion (length 1 within 1e-3), normalised.
  std::array<double, 4> unitQuaternion(const std::string& key) const;

  [[noreturn]] void fail(const std::string& what) const;
  const std::string& context() const { return context_; }
  const nlohmann::json& raw() const { return node_; }

 private:
  nlohmann::json node_;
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

}  // namespace aramis
