#include <gtest/gtest.h>

#include "comuros/json_file.h"
#include "comuros/text.h"

namespace comuros {
namespace {

TEST(Text, SplitTrimJoin) {
  EXPECT_EQ(text::split("a,b,,c", ','), (std::vector<std::string>{"a", "b", "", "c"}));
  EXPECT_TRUE(text::split("", ',').empty());
  EXPECT_EQ(text::trim("  x y \n"), "x y");
  EXPECT_EQ(text::join({"a", "b"}, ", "), "a, b");
  EXPECT_EQ(text::lower("RoBoT_Dog"), "robot_dog");
}

TEST(JsonFile, ErrorsNameTheFileAndThePlace) {
  auto missing = read_json_file("/nonexistent/file.json");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_NE(missing.error().message.find("/nonexistent/file.json"), std::string::npos);
  auto bad = parse_json("{\"a\": [1, 2", "robots.json");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("robots.json: not valid JSON at byte"), std::string::npos);
}

TEST(Text, Utf8ValidationRejectsEveryMalformedForm) {
  EXPECT_TRUE(text::valid_utf8(""));
  EXPECT_TRUE(text::valid_utf8("plain ascii\n\t"));
  EXPECT_TRUE(text::valid_utf8("\xc3\xbc \xe2\x82\xac \xf0\x9f\xa4\x96"));  // u-umlaut, euro, robot
  EXPECT_FALSE(text::valid_utf8("\xff"));                // never a lead byte
  EXPECT_FALSE(text::valid_utf8("\x80"));                // a lone continuation byte
  EXPECT_FALSE(text::valid_utf8("caf\xc3"));             // truncated
  EXPECT_FALSE(text::valid_utf8("\xc0\xaf"));            // overlong '/'
  EXPECT_FALSE(text::valid_utf8("\xed\xa0\x80"));        // surrogate U+D800
  EXPECT_FALSE(text::valid_utf8("\xf4\x90\x80\x80"));    // above U+10FFFF
  EXPECT_EQ(text::utf8_sequence_length("a\xe2\x82\xac", 1), 3u);
  EXPECT_EQ(text::utf8_sequence_length("a", 5), 0u) << "past the end";
}

}  // namespace
}  // namespace comuros

namespace comuros::text {
namespace {

TEST(Text, TopicSafeNamesAreLettersDigitsUnderscoresAndDashes) {
  EXPECT_TRUE(topic_safe_name("Robot-Dog_2"));
  for (const char* bad : {"", "my robot", "a/b", "x.y", "dog*", "caf\xc3\xa9"}) EXPECT_FALSE(topic_safe_name(bad)) << bad;
}

}  // namespace
}  // namespace comuros::text
