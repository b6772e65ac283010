// The one bounded JSON reader (docs/formats/json.md): depth limit, duplicate keys, whole numbers, booleans,
// magnitudes, canonical ids; and the tree shared, not copied, between readers.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "aramis/model/json_reader.hpp"

using aramis::model::ConfigError;
using aramis::model::JsonReader;

namespace {

std::string nestedArrays(int levels) { return std::string(levels, '[') + std::string(levels, ']'); }

std::string errorOf(const std::string& text) {
  try {
    model::JsonReader::fromText(text, "t.json");
  } catch (const model::ConfigError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(JsonReader, DepthIsBoundedAtTheDocumentedLimit) {
  EXPECT_EQ(errorOf(nestedArrays(aramis::model::kMaxJsonDepth)), "");
  const std::string e = errorOf(nestedArrays(aramis::model::kMaxJsonDepth + 1));
  EXPECT_NE(e.find("t.json: JSON nested deeper than 64 levels"), std::string::npos) << e;
  for (const int levels : {1000, 100000, 1000000})
    EXPECT_NE(errorOf(nestedArrays(levels)).find("nested deeper"), std::string::npos) << levels;
}

TEST(JsonReader, DuplicateKeysAnywhereAreRefusedWithTheirPath) {
  EXPECT_NE(errorOf(R"({"a": 1, "a": 2})").find("key 'a' appears twice"), std::string::npos);
  const std::string e = errorOf(R"({"tracks": {"1": {"grip": 0}, "2": {"grip": 1, "grip": 0}}})");
  EXPECT_NE(e.find("'tracks.2.grip' appears twice"), std::string::npos) << e;
  EXPECT_NE(errorOf(R"({"l": [{"x": 1}, {"x": 1, "x": 1}]})").find("appears twice"), std::string::npos);
  // The same key in sibling objects is not a duplicate.
  EXPECT_EQ(errorOf(R"({"l": [{"x": 1}, {"x": 2}], "m": {"x": 3}})"), "");
}

TEST(JsonReader, NumbersHaveExactTypesAndBoundedMagnitude) {
  const model::JsonReader r = model::JsonReader::fromText(
      R"({"i": 3, "f": 1.5, "w": 2.0, "s": "1", "b": true, "big": 1e300, "neg": -4, "huge": 1e10})", "t.json");
  EXPECT_EQ(r.integer("i"), 3);
  EXPECT_EQ(r.integer("w"), 2);
  EXPECT_EQ(r.integer("neg"), -4);
  EXPECT_THROW(r.integer("f"), model::ConfigError);
  EXPECT_THROW(r.integer("s"), model::ConfigError);
  EXPECT_THROW(r.integer("huge"), model::ConfigError);  // beyond int
  EXPECT_THROW(r.number("big"), model::ConfigError);
  EXPECT_THROW(r.boolean("i"), model::ConfigError);
  EXPECT_TRUE(r.boolean("b"));
  EXPECT_FALSE(r.boolean("missing", false));
  EXPECT_DOUBLE_EQ(r.numberIn("f", 1.0, 2.0), 1.5);
  try {
    r.numberIn("f", 2.0, 3.0);
    FAIL();
  } catch (const model::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("t.json.f: 1.5 is outside the allowed range [2, 3]"), std::string::npos)
        << e.what();
  }
}

TEST(JsonReader, CanonicalIntegersOnly) {
  int v = 0;
  for (const char* ok : {"0", "1", "4", "123456789"}) EXPECT_TRUE(aramis::model::parseCanonicalInt(ok, v)) << ok;
  for (const char* bad : {"", "01", " 1", "1 ", "+1", "-1", "1.0", "1e2", "x", "1234567890"})
    EXPECT_FALSE(aramis::model::parseCanonicalInt(bad, v)) << bad;
}

// Children share the tree: a reader and its child stay valid after the parent is gone.
TEST(JsonReader, ChildrenOutliveTheirParent) {
  model::JsonReader leaf = model::JsonReader::fromText(R"({"a": {"b": [1, 2, {"c": "x"}]}})", "t.json");
  leaf = leaf.child("a").child("b").element(2);
  EXPECT_EQ(leaf.string("c"), "x");
  EXPECT_EQ(leaf.context(), "t.json.a.b[2]");
}

// Random garbage and random truncations of a valid document: a ConfigError or a document, never anything else.
TEST(JsonReader, RandomBytesGiveAConfigErrorOrADocument) {
  const std::string valid = R"({"schema": "aramis.task/1", "tracks": [{"track": 1, "tasklets": [{"type": "2d"}]}]})";
  std::mt19937 rng(23);
  for (int i = 0; i < 3000; ++i) {
    std::string s = valid.substr(0, rng() % (valid.size() + 1));
    for (int k = 0; k < 3; ++k)
      if (!s.empty()) s[rng() % s.size()] = static_cast<char>(rng() % 256);
    try {
      const model::JsonReader r = model::JsonReader::fromText(s, "fuzz");
      (void)r.has("tracks");
    } catch (const model::ConfigError&) {
    }
  }
  SUCCEED() << "no exception other than ConfigError escaped 3000 mutated documents";
}
