#include "cli/json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace fcgrasp::cli {
namespace {

using nlohmann::ordered_json;
using ::testing::HasSubstr;
using ::testing::Not;

TEST(JsonTest, ParsesDocuments) {
  const nlohmann::json v = ParseJson(
      R"({"a": [1, -2.5e-3, true, false, null], "s": "x\"\\\n\u00e9", "o": {}, "e": []})");
  ASSERT_EQ(v.at("a").size(), 5u);
  EXPECT_EQ(v.at("a")[0].get<double>(), 1.0);
  EXPECT_EQ(v.at("a")[1].get<double>(), -2.5e-3);
  EXPECT_TRUE(v.at("a")[2].get<bool>());
  EXPECT_TRUE(v.at("a")[4].is_null());
  EXPECT_EQ(v.at("s").get<std::string>(), "x\"\\\n\xc3\xa9");
  EXPECT_TRUE(v.at("o").empty());
  EXPECT_TRUE(v.contains("e"));
  EXPECT_FALSE(v.contains("z"));
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseJson(text);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(JsonTest, MalformedInputIsOneLineNamingThePlaceAndTheProblem) {
  // A document cut short says so, and nothing about what could have followed.
  EXPECT_EQ(ErrorOf("{\"grasps\": ["), "line 1, column 13: unexpected end of input");
  EXPECT_EQ(ErrorOf(""), "line 1, column 1: unexpected end of input");
  EXPECT_THAT(ErrorOf("{\"a\": 1,\n \"b\" 2}"), HasSubstr("line 2, column 6: "));
  EXPECT_THAT(ErrorOf("{\"a\": 1,\n \"b\" 2}"), HasSubstr("expected ':'"));
  EXPECT_THAT(ErrorOf("[1, 2 3]"), HasSubstr("expected ']'"));
  EXPECT_THAT(ErrorOf("[1.2.3]"), HasSubstr("line 1, column "));
  EXPECT_THAT(ErrorOf("\"abc"), HasSubstr("missing closing quote"));
  EXPECT_THAT(ErrorOf("{} x"), HasSubstr("expected end of input"));
  EXPECT_THAT(ErrorOf("nul"), HasSubstr("invalid literal"));
  EXPECT_THAT(ErrorOf("[\"a\nb\"]"), HasSubstr("control character"));
  EXPECT_THAT(ErrorOf("[1e999]"), HasSubstr("1e999"));
  for (const std::string text : {"{\"a\": [1,\n2,\n", "[\"\n\"]", "{\"a\" 1}", "[1e999]"}) {
    const std::string e = ErrorOf(text);
    EXPECT_FALSE(e.empty()) << text;
    EXPECT_THAT(e, Not(HasSubstr("json.exception"))) << e;
    EXPECT_THAT(e, Not(HasSubstr("syntax error"))) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  // Deep nesting is data, not a crash.
  EXPECT_THAT(ErrorOf(std::string(100000, '[')), HasSubstr("unexpected end of input"));
}

TEST(JsonTest, DumpBreaksContainersDownToTheDepthAndKeepsScalarListsOnOneLine) {
  ordered_json doc;
  doc["input"] = "sphere";
  doc["points"] = 762;
  doc["mu"] = 0.5;
  doc["reference"] = ordered_json::array({0.0, -1.5, 1e-20});
  doc["grasps"] = ordered_json::array();
  doc["grasps"].push_back(
      {{"contacts", ordered_json::array({{{"index", 3}, {"edges", {{1, 2}, {3, 4}}}}})},
       {"epsilon", nullptr}});
  doc["grasps"].push_back({{"contacts", ordered_json::array()}, {"epsilon", NAN}});
  doc["timing_ms"] = {{"load", 0.25}, {"plan", INFINITY}};
  doc["empty"] = ordered_json::object();
  EXPECT_EQ(DumpJson(doc, 4),
            "{\n"
            "  \"input\": \"sphere\",\n"
            "  \"points\": 762,\n"
            "  \"mu\": 0.5,\n"
            "  \"reference\": [0.0,-1.5,1e-20],\n"
            "  \"grasps\": [\n"
            "    {\n"
            "      \"contacts\": [\n"
            "        {\"index\":3,\"edges\":[[1,2],[3,4]]}\n"
            "      ],\n"
            "      \"epsilon\": null\n"
            "    },\n"
            "    {\n"
            "      \"contacts\": [],\n"
            "      \"epsilon\": null\n"
            "    }\n"
            "  ],\n"
            "  \"timing_ms\": {\"load\":0.25,\"plan\":null},\n"
            "  \"empty\": {}\n"
            "}\n");
  EXPECT_EQ(DumpJson(doc, 0), doc.dump() + "\n");
  EXPECT_EQ(DumpJson(ordered_json(7), 3), "7\n");
  // What it writes reads back to the same document (NaN and infinity excepted).
  doc["grasps"][1]["epsilon"] = 2.0;
  doc["timing_ms"]["plan"] = 1.0 / 3.0;
  for (int depth = 0; depth < 6; ++depth) {
    EXPECT_EQ(ordered_json::parse(DumpJson(doc, depth)), doc) << depth;
  }
}

// The writer gives DumpJson's text without holding the document.
TEST(JsonTest, ObjectWriterWritesWhatDumpWrites) {
  ordered_json grasp1 = {{"contacts", ordered_json::array({{{"index", 3}, {"p", {0.5, -1}}}})},
                         {"epsilon", nullptr}};
  ordered_json grasp2 = {{"contacts", ordered_json::array()}, {"epsilon", 0.25}};
  ordered_json doc;
  doc["input"] = "a \"b\"";
  doc["reference"] = {0.0, 1e300, -2.5};
  doc["grasps"] = {grasp1, grasp2};
  doc["none"] = ordered_json::array();
  doc["timing_ms"] = {{"load", 1.5}};
  for (int depth = 1; depth < 6; ++depth) {
    std::ostringstream out;
    JsonObjectWriter writer(out, depth);
    writer.Member("input", doc["input"]);
    writer.Member("reference", doc["reference"]);
    writer.BeginArray("grasps");
    writer.Element(grasp1);
    writer.Element(grasp2);
    writer.EndArray();
    writer.BeginArray("none");
    writer.EndArray();
    writer.Member("timing_ms", doc["timing_ms"]);
    writer.Finish();
    // DumpJson writes "grasps" on one line below depth 2; the writer always breaks it.
    if (depth >= 2) {
      EXPECT_EQ(out.str(), DumpJson(doc, depth)) << depth;
    }
    EXPECT_EQ(ordered_json::parse(out.str()), doc) << depth;
  }
  std::ostringstream empty;
  JsonObjectWriter(empty, 3).Finish();
  EXPECT_EQ(empty.str(), "{}\n");
}

TEST(JsonTest, StringsAreEscapedAndBadUtf8IsReplaced) {
  ordered_json doc;
  doc["path"] = std::string("a\"b\\c\nd\te\x01 \xc3\xa9");
  doc["latin1"] = std::string("caf\xe9.pcd");
  const std::string text = DumpJson(doc, 1);
  EXPECT_THAT(text, HasSubstr(R"("a\"b\\c\nd\te\u0001 )"
                              "\xc3\xa9\""));
  EXPECT_THAT(text, HasSubstr("\"caf\xef\xbf\xbd.pcd\""));
  EXPECT_EQ(ParseJson(text).at("path").get<std::string>(), doc["path"].get<std::string>());
}

// Significant digits of a number's text: its mantissa without leading and trailing zeros.
int SignificantDigits(const std::string& text) {
  std::string digits;
  for (const char c : text) {
    if (c == 'e' || c == 'E') break;
    if (c >= '0' && c <= '9') digits += c;
  }
  const size_t first = digits.find_first_not_of('0');
  if (first == std::string::npos) return 1;
  const size_t last = digits.find_last_not_of('0');
  return static_cast<int>(last - first + 1);
}

std::uint64_t Bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof(b));
  return b;
}

double FromBits(std::uint64_t b) {
  double x;
  std::memcpy(&x, &b, sizeof(x));
  return x;
}

std::string ToChars(double x, std::chars_format format) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), x, format);
  EXPECT_EQ(ec, std::errc());
  return std::string(buf, end);
}

std::string ToChars(double x) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), x);
  EXPECT_EQ(ec, std::errc());
  return std::string(buf, end);
}

// How nlohmann's text of the doubles of one kind compares with the shortest text.
struct Shortness {
  size_t count = 0;
  size_t more_digits = 0;  // more significant digits than the shortest round trip
  size_t longer = 0;       // more characters than std::to_chars
  int worst_digits = 0, worst_length = 0;
  double worst_digits_value = 0.0, worst_length_value = 0.0;

  std::string Share(size_t n) const {
    return std::to_string(n) + " of " + std::to_string(count) + " (" +
           std::to_string(100.0 * n / count) + " %)";
  }
};

// A million doubles of five kinds: all bit patterns (every magnitude, subnormals, negatives),
// uniform values scaled over 60 decades, short decimals such as 0.1 or -2.5e-7 (what people
// type, and what round numbers become), subnormals, and integers up to 2^53; and the edge
// values. Each must read back bit for bit, through nlohmann and through strtod (what a tool
// outside the project uses). Its significant digits are compared with the shortest round trip
// (std::to_chars, scientific), its length with std::to_chars' shortest text.
TEST(JsonTest, DoublesReadBackBitIdenticalAndAreAlmostAlwaysShortest) {
  std::mt19937_64 rng(20240613);
  const char* kKinds[] = {"bit patterns", "scaled uniform", "short decimals", "subnormals",
                          "integers"};
  constexpr int kKindCount = 5;
  std::vector<std::pair<double, int>> values;  // value, kind
  for (const double x :
       {0.0, -0.0, 1.0, 0.1, 1.0 / 3.0, 5e-324, -5e-324, std::numeric_limits<double>::min(),
        std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
        std::numeric_limits<double>::epsilon(), 9007199254740992.0, 1e14, 1e15, 1e16, 1e-5,
        0.05000000000000001}) {
    values.emplace_back(x, 0);
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> decade(-30, 30);
  std::uniform_int_distribution<int> short_digits(1, 999999);
  std::uniform_int_distribution<int> short_exponent(-12, 12);
  const size_t kCount = 1000000;
  while (values.size() < kCount) {
    const int kind = static_cast<int>(values.size() % kKindCount);
    const double sign = rng() & 1 ? -1.0 : 1.0;
    double x = 0.0;
    switch (kind) {
      case 0:
        x = FromBits(rng());
        break;
      case 1:
        x = sign * unit(rng) * std::pow(10.0, decade(rng));
        break;
      case 2:
        x = sign * std::strtod((std::to_string(short_digits(rng)) + "e" +
                                std::to_string(short_exponent(rng)))
                                   .c_str(),
                               nullptr);
        break;
      case 3:
        x = FromBits(rng() & 0x800fffffffffffffULL);  // exponent field 0
        break;
      case 4:
        x = sign * static_cast<double>(rng() >> 11);
        break;
    }
    if (std::isfinite(x)) values.emplace_back(x, kind);
  }

  size_t round_trip_failures = 0;
  Shortness all, by_kind[kKindCount];
  for (const auto& [x, kind] : values) {
    const std::string text = nlohmann::json(x).dump();
    const double back = nlohmann::json::parse(text).get<double>();
    const double back_strtod = std::strtod(text.c_str(), nullptr);
    if (Bits(back) != Bits(x) || Bits(back_strtod) != Bits(x)) {
      if (++round_trip_failures <= 10) ADD_FAILURE() << text << " does not read back as " << x;
    }
    const int digits = SignificantDigits(text);
    const int extra_digits = digits - SignificantDigits(ToChars(x, std::chars_format::scientific));
    const int extra_length = static_cast<int>(text.size()) - static_cast<int>(ToChars(x).size());
    // Never fewer digits than the shortest (it would not read back), never more than 17.
    EXPECT_GE(extra_digits, 0) << text;
    EXPECT_LE(digits, 17) << text;
    EXPECT_LE(text.size(), 24u) << text;  // as long as "-2.2250738585072014e-308"
    for (Shortness* s : {&all, &by_kind[kind]}) {
      ++s->count;
      s->more_digits += extra_digits > 0;
      s->longer += extra_length > 0;
      if (extra_digits > s->worst_digits) {
        s->worst_digits = extra_digits;
        s->worst_digits_value = x;
      }
      if (extra_length > s->worst_length) {
        s->worst_length = extra_length;
        s->worst_length_value = x;
      }
    }
  }
  EXPECT_EQ(round_trip_failures, 0u);

  // Grisu2, nlohmann's printer, finds the shortest digits for all but a few doubles in 10,000;
  // for those it writes up to 17 digits (5.1011e-05 as 5.1010999999999997e-05). Its text is
  // longer than to_chars' more often, for its layout: "5.0" for 5, fixed notation up to 1e15
  // ("100000000000000.0" for 1e14), always an exponent from there on.
  RecordProperty("more_digits_than_shortest", all.Share(all.more_digits));
  RecordProperty("worst_extra_digits", all.worst_digits);
  RecordProperty("worst_extra_digits_value", ToChars(all.worst_digits_value));
  RecordProperty("longer_text_than_to_chars", all.Share(all.longer));
  RecordProperty("worst_extra_characters", all.worst_length);
  for (int k = 0; k < kKindCount; ++k) {
    RecordProperty(std::string("more_digits_") + kKinds[k],
                   by_kind[k].Share(by_kind[k].more_digits));
  }
  std::cout << "nlohmann's doubles against the shortest over " << all.count << " values:\n";
  for (int k = -1; k < kKindCount; ++k) {
    const Shortness& s = k < 0 ? all : by_kind[k];
    std::cout << "  " << (k < 0 ? "all" : kKinds[k]) << ": more digits " << s.Share(s.more_digits)
              << ", at most " << s.worst_digits << " more (" << ToChars(s.worst_digits_value)
              << " as " << nlohmann::json(s.worst_digits_value).dump() << "); longer text "
              << s.Share(s.longer) << ", at most " << s.worst_length << " characters more ("
              << ToChars(s.worst_length_value) << " as "
              << nlohmann::json(s.worst_length_value).dump() << ")\n";
  }
  EXPECT_LT(all.more_digits, all.count / 1000);  // Grisu2's own figure: shortest in > 99.9 %
}

// The plan's hand-formatted numbers: shortest round trip (std::to_chars), read back by nlohmann
// bit for bit; integral values keep a ".0"; non-finite values are null; the vector form is an
// array of three.
TEST(JsonTest, AppendedNumbersReadBackBitIdenticalAndShortest) {
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<std::uint64_t> bits;
  std::string text = "[";
  std::vector<double> values = {0.0, -0.0, 1.0, -3.0, 0.5, 1e20, 1e-300, 5e-324,
                                std::numeric_limits<double>::max(), 0.1, 1.0 / 3.0};
  while (values.size() < 20000) {
    const std::uint64_t b = bits(rng);
    double d;
    std::memcpy(&d, &b, sizeof d);
    if (std::isfinite(d)) values.push_back(d);
  }
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) text.push_back(',');
    AppendJsonNumber(&text, values[i]);
  }
  text.push_back(']');
  const nlohmann::json back = ParseJson(text);
  ASSERT_EQ(back.size(), values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    const double d = back[i].get<double>();
    EXPECT_EQ(std::memcmp(&d, &values[i], sizeof d), 0) << i;
  }
  std::string one;
  AppendJsonNumber(&one, 1.0);
  EXPECT_EQ(one, "1.0");
  one.clear();
  AppendJsonNumber(&one, 0.1);
  EXPECT_EQ(one, "0.1");
  one.clear();
  AppendJsonNumber(&one, std::nan(""));
  AppendJsonNumber(&one, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(one, "nullnull");
  one.clear();
  AppendJsonNumber(&one, 42LL);
  AppendJsonVector3(&one, Eigen::Vector3d(1.5, -2.0, 0.25));
  EXPECT_EQ(one, "42[1.5,-2.0,0.25]");
}

}  // namespace
}  // namespace fcgrasp::cli
