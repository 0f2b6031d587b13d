// The small text forms of compose files: interpolation, .env, command strings,
// durations and signal names.
#include <gtest/gtest.h>

#include <csignal>

#include "comuros/launch/dotenv.h"
#include "comuros/launch/durations.h"
#include "comuros/launch/interpolate.h"
#include "comuros/launch/shell_words.h"

namespace comuros::launch {
namespace {

std::optional<std::string> lookup(const std::string& name) {
  if (name == "SET") return std::string("value");
  if (name == "EMPTY") return std::string();
  return std::nullopt;
}

std::string interpolated(const std::string& text, std::vector<std::string>* warnings_out = nullptr) {
  std::vector<std::string> warnings;
  auto result = interpolate(text, lookup, warnings);
  if (warnings_out != nullptr) *warnings_out = warnings;
  return result ? *result : "ERROR: " + result.error().message;
}

TEST(Interpolate, PlainAndBracedReferences) {
  EXPECT_EQ(interpolated("a-$SET-b"), "a-value-b");
  EXPECT_EQ(interpolated("${SET}x"), "valuex");
  EXPECT_EQ(interpolated("no references"), "no references");
  EXPECT_EQ(interpolated("cost $$5 and $${SET}"), "cost $5 and ${SET}");
}

TEST(Interpolate, DefaultsDistinguishUnsetFromEmpty) {
  EXPECT_EQ(interpolated("${MISSING:-fallback}"), "fallback");
  EXPECT_EQ(interpolated("${EMPTY:-fallback}"), "fallback");
  EXPECT_EQ(interpolated("${EMPTY-fallback}"), "");
  EXPECT_EQ(interpolated("${MISSING-fallback}"), "fallback");
  EXPECT_EQ(interpolated("${SET:-fallback}"), "value");
  EXPECT_EQ(interpolated("${MISSING:-}"), "");
  EXPECT_EQ(interpolated("/tmp/${MISSING:-a/b c}/x"), "/tmp/a/b c/x");
}

TEST(Interpolate, UnsetWithoutDefaultIsEmptyWithAWarning) {
  std::vector<std::string> warnings;
  EXPECT_EQ(interpolated("[${MISSING}]", &warnings), "[]");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("MISSING is not set"), std::string::npos);
  interpolated("${MISSING:-x}", &warnings);
  EXPECT_TRUE(warnings.empty()) << "a default is not worth a warning";
}

TEST(Interpolate, RequiredVariables) {
  EXPECT_EQ(interpolated("${SET:?needed}"), "value");
  const std::string missing = interpolated("${MISSING:?set the robot name}");
  EXPECT_NE(missing.find("required variable MISSING is not set: set the robot name"), std::string::npos) << missing;
  EXPECT_NE(interpolated("${EMPTY:?x}").find("is empty"), std::string::npos);
  EXPECT_EQ(interpolated("${EMPTY?x}"), "");
}

TEST(Interpolate, BadSyntaxIsAnErrorThatSaysHowToWriteADollar) {
  for (const char* text : {"${SET", "${}", "${1X}", "$", "price $5", "${SET:+alt}", "${SET#x}"}) {
    const std::string result = interpolated(text);
    EXPECT_EQ(result.rfind("ERROR: invalid interpolation", 0), 0u) << text << " -> " << result;
    EXPECT_NE(result.find("$$"), std::string::npos) << result;
  }
}

TEST(Dotenv, ParsesTheDockerComposeForm) {
  auto values = parse_dotenv(
      "# settings\n\nCOMUROS_DOMAIN=7\nexport COMUROS_PARTITION = lab \nQUOTED=\"a # b\"\nSINGLE='x y'\n"
      "COMMENTED=on # trailing comment\nEMPTY=\nURL=http://host:1/a=b\n",
      ".env");
  ASSERT_TRUE(values) << values.error().message;
  EXPECT_EQ(values->at("COMUROS_DOMAIN"), "7");
  EXPECT_EQ(values->at("COMUROS_PARTITION"), "lab");
  EXPECT_EQ(values->at("QUOTED"), "a # b");
  EXPECT_EQ(values->at("SINGLE"), "x y");
  EXPECT_EQ(values->at("COMMENTED"), "on");
  EXPECT_EQ(values->at("EMPTY"), "");
  EXPECT_EQ(values->at("URL"), "http://host:1/a=b");
}

TEST(Dotenv, ErrorsNameTheLine) {
  auto no_equals = parse_dotenv("A=1\nJUST_A_WORD\n", "deploy/.env");
  ASSERT_FALSE(no_equals);
  EXPECT_NE(no_equals.error().message.find("deploy/.env:2: 'JUST_A_WORD' is not KEY=VALUE"), std::string::npos)
      << no_equals.error().message;
  auto bad_name = parse_dotenv("9LIVES=1\n", ".env");
  ASSERT_FALSE(bad_name);
  EXPECT_NE(bad_name.error().message.find(".env:1: '9LIVES' is not a variable name"), std::string::npos);
  auto open_quote = parse_dotenv("A=\"unterminated\n", ".env");
  ASSERT_FALSE(open_quote);
  EXPECT_NE(open_quote.error().message.find("no closing \""), std::string::npos);
}

TEST(ShellWords, SplitsLikeDockerCompose) {
  auto words = split_shell_words("comuros-chat --bind 127.0.0.1  'two words' \"say \\\"hi\\\"\" a\\ b");
  ASSERT_TRUE(words) << words.error().message;
  EXPECT_EQ(*words, (std::vector<std::string>{"comuros-chat", "--bind", "127.0.0.1", "two words", "say \"hi\"", "a b"}));
  EXPECT_TRUE(split_shell_words("   ")->empty());
  EXPECT_FALSE(split_shell_words("echo 'open"));
  EXPECT_FALSE(split_shell_words("echo \"open"));
}

TEST(Durations, ComposeForms) {
  EXPECT_EQ(parse_duration("10s").value(), std::chrono::milliseconds(10000));
  EXPECT_EQ(parse_duration("1m30s").value(), std::chrono::milliseconds(90000));
  EXPECT_EQ(parse_duration("500ms").value(), std::chrono::milliseconds(500));
  EXPECT_EQ(parse_duration("1.5s").value(), std::chrono::milliseconds(1500));
  EXPECT_EQ(parse_duration("1h").value(), std::chrono::milliseconds(3600000));
  for (const char* bad : {"", "10", "s", "10 s", "ten seconds", "5d"}) EXPECT_FALSE(parse_duration(bad)) << bad;
}

TEST(Signals, NamesAndNumbers) {
  EXPECT_EQ(parse_signal("SIGTERM").value(), SIGTERM);
  EXPECT_EQ(parse_signal("INT").value(), SIGINT);
  EXPECT_EQ(parse_signal("9").value(), SIGKILL);
  EXPECT_FALSE(parse_signal("SIGSTOPPLEASE"));
  EXPECT_FALSE(parse_signal("0"));
}

}  // namespace
}  // namespace comuros::launch
