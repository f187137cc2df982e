// parse_json_text: malformed text, the size cap and the depth cap, checked before parsing.

#include "io/json_input.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace sphbim::io {
namespace {

using test::error_of;

TEST(ParseJsonText, ParsesAnObject) {
  const Json j = parse_json_text(R"({"a": [1, 2.5, "x"], "b": {"c": null}})");
  EXPECT_EQ(j["a"][1], 2.5);
  EXPECT_TRUE(j["b"]["c"].is_null());
}

TEST(ParseJsonText, MalformedTextGivesItsPosition) {
  const auto e = error_of([] { parse_json_text("{\"a\": 1,\n \"b\": }"); });
  EXPECT_EQ(e.key(), "");
  EXPECT_NE(std::string(e.what()).find("malformed JSON"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).find("[json.exception"), std::string::npos) << e.what();
}

TEST(ParseJsonText, NonFiniteLiteralsAreMalformed) {
  for (const char* text : {R"({"x": NaN})", R"({"x": Infinity})", R"({"x": -inf})"}) {
    const auto e = error_of([&] { parse_json_text(text); });
    EXPECT_NE(std::string(e.what()).find("malformed JSON"), std::string::npos) << text;
  }
}

TEST(ParseJsonText, NumberOverflowIsRefused) {
  const auto e = error_of([] { parse_json_text(R"({"x": 1e400})"); });
  EXPECT_NE(std::string(e.what()).find("malformed JSON"), std::string::npos) << e.what();
}

TEST(ParseJsonText, EmptyAndTrailingTextAreMalformed) {
  EXPECT_THROW(parse_json_text(""), InputError);
  EXPECT_THROW(parse_json_text("{} {}"), InputError);
}

TEST(ParseJsonText, DuplicateKeysAreRefused) {
  const auto e = error_of([] { parse_json_text(R"({"a": {"b": 1, "b": 2}})"); });
  EXPECT_NE(std::string(e.what()).find("duplicate key \"b\""), std::string::npos) << e.what();
  EXPECT_NO_THROW(parse_json_text(R"([{"b": 1}, {"b": 2}])"));  // same key, other objects
}

TEST(ParseJsonText, SizeCapIsCheckedFirst) {
  const ParseLimits limits{10, 32};
  EXPECT_NO_THROW(parse_json_text("[1,2,3,45]", limits));
  const auto e = error_of([&] { parse_json_text("[1,2,3,456]", limits); });
  EXPECT_NE(std::string(e.what()).find("exceeds the limit"), std::string::npos) << e.what();
}

std::string nested(int depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

TEST(ParseJsonText, DepthCapAllowsTheLimitAndRefusesOneMore) {
  const ParseLimits limits{1u << 20, 8};
  EXPECT_NO_THROW(parse_json_text(nested(8), limits));
  const auto e = error_of([&] { parse_json_text(nested(9), limits); });
  EXPECT_NE(std::string(e.what()).find("nesting deeper than 8"), std::string::npos) << e.what();
}

TEST(ParseJsonText, HostileDepthIsRefusedWithoutRecursion) {
  // A million levels would overflow the stack of a recursive parser.
  const std::string text(1'000'000, '[');
  EXPECT_THROW(parse_json_text(text, {2u << 20, 32}), InputError);
}

TEST(ParseJsonText, BracketsInsideStringsDoNotCount) {
  const ParseLimits limits{1u << 20, 2};
  EXPECT_NO_THROW(parse_json_text(R"({"a": "[[[[{{{{", "b": "\"[[[[\\"})", limits));
  EXPECT_THROW(parse_json_text(R"({"a": "\\", "b": [[1]]})", limits), InputError);
}

}  // namespace
}  // namespace sphbim::io
