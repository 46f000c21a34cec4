#include "shaderlamps/core/json.h"

#include <functional>

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParseJson, SyntaxErrorNamesLine) {
  const std::string message = ErrorOf([] { ParseJson("{\n  \"a\": 1,\n  oops\n}", "p.json"); });
  EXPECT_EQ(message.rfind("p.json:3: column", 0), 0u) << message;
}

TEST(ParseJson, NumberOverflowIsAnInputError) {
  // Regression from scripts/fuzz: nlohmann reports this as out_of_range, not parse_error.
  const std::string message = ErrorOf([] { ParseJson(R"({"a": 1111111111111111111E11111111111111111111})", "p.json"); });
  EXPECT_EQ(message.rfind("p.json: invalid JSON: number overflow", 0), 0u) << message;
}

TEST(JsonReader, ReadsValuesAndRejectsUnknownKeys) {
  const nlohmann::json j = nlohmann::json::parse(R"({"a": 1.5, "b": [1, 2, 3], "c": {"d": "x"}, "e": 2})");
  JsonReader reader(j, "f.json");
  EXPECT_DOUBLE_EQ(reader.GetDouble("a"), 1.5);
  EXPECT_EQ(reader.GetDoubleArray("b", 3).size(), 3u);
  EXPECT_EQ(reader.Child("c").GetString("d"), "x");
  EXPECT_EQ(reader.GetInt("missing", 7), 7);
  EXPECT_EQ(ErrorOf([&] { reader.Finish(); }),
            "f.json: at /e: unknown key (expected one of: a, b, c, missing)");
  EXPECT_EQ(reader.GetInt("e"), 2);
  EXPECT_NO_THROW(reader.Finish());
}

TEST(JsonReader, TypeAndRangeErrorsNamePath) {
  const nlohmann::json j = nlohmann::json::parse(R"({"p": [{"fx": "big"}], "n": [1, 2]})");
  JsonReader reader(j, "f.json");
  EXPECT_EQ(ErrorOf([&] { reader.Child("p").At(0).GetDouble("fx"); }),
            "f.json: at /p/0/fx: expected a number, found a string");
  EXPECT_EQ(ErrorOf([&] { reader.GetDoubleArray("n", 3); }),
            "f.json: at /n: expected an array of 3 numbers, found 2 elements");
  EXPECT_EQ(ErrorOf([&] { reader.GetDouble("q"); }), "f.json: at /q: missing required key");
}

}  // namespace
}  // namespace shaderlamps
