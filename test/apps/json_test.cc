#include "apps/json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fcgrasp::apps {
namespace {

using ::testing::HasSubstr;

TEST(JsonTest, ParsesDocuments) {
  const JsonValue v = JsonValue::Parse(
      R"({"a": [1, -2.5e-3, true, false, null], "s": "x\"\\\n\u00e9", "o": {}, "e": []})");
  ASSERT_EQ(v.At("a").AsArray().size(), 5u);
  EXPECT_EQ(v.At("a").AsArray()[0].AsNumber(), 1.0);
  EXPECT_EQ(v.At("a").AsArray()[1].AsNumber(), -2.5e-3);
  EXPECT_TRUE(v.At("a").AsArray()[2].AsBool());
  EXPECT_TRUE(v.At("a").AsArray()[4].is_null());
  EXPECT_EQ(v.At("s").AsString(), "x\"\\\n\xc3\xa9");
  EXPECT_TRUE(v.At("o").AsObject().empty());
  EXPECT_TRUE(v.Has("e"));
  EXPECT_FALSE(v.Has("z"));
}

TEST(JsonTest, NumbersRoundTripExactly) {
  for (double x : {0.1, 1.0 / 3.0, -1e-300, 6.02214076e23, 0.05000000000000001}) {
    EXPECT_EQ(JsonValue::Parse(JsonNumber(x)).AsNumber(), x);
  }
  EXPECT_EQ(JsonNumber(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(JsonNumber(INFINITY), "null");
  EXPECT_EQ(JsonValue::Parse(JsonString("tab\there \"q\"")).AsString(), "tab\there \"q\"");
}

std::string ErrorOf(const std::string& text) {
  try {
    JsonValue::Parse(text);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(JsonTest, MalformedInputNamesTheProblemAndPlace) {
  EXPECT_THAT(ErrorOf(""), HasSubstr("unexpected end of input"));
  EXPECT_THAT(ErrorOf("{\"a\": 1,\n \"b\" 2}"), HasSubstr("line 2, column 6: expected ':'"));
  EXPECT_THAT(ErrorOf("[1, 2"), HasSubstr("expected ',' or ']'"));
  EXPECT_THAT(ErrorOf("[1.2.3]"), HasSubstr("malformed number"));
  EXPECT_THAT(ErrorOf("\"abc"), HasSubstr("unterminated string"));
  EXPECT_THAT(ErrorOf("{} x"), HasSubstr("unexpected text after"));
  EXPECT_THAT(ErrorOf(std::string(1000, '[')), HasSubstr("nesting deeper"));
  EXPECT_THAT(ErrorOf("nul"), HasSubstr("unexpected character 'n'"));
  const JsonValue v = JsonValue::Parse("{\"a\": 1}");
  try {
    v.At("a").AsString();
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected a JSON string, found number"));
  }
  EXPECT_THROW(v.At("b"), std::runtime_error);
}

}  // namespace
}  // namespace fcgrasp::apps
