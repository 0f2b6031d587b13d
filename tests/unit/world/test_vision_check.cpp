// The VLM check's request to the gateway's vision route and the reading of its reply.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "comuros/driver_sim/vision_check.h"

namespace comuros::driver_sim {
namespace {

using nlohmann::json;

TEST(VisionCheck, TheRequestCarriesTheQuestionTheFrameAndTheVerdictSchema) {
  const cv::Mat frame(36, 48, CV_8UC3, cv::Scalar(40, 200, 40));
  auto request = make_vision_request("Is the blue ball inside the box?", frame);
  ASSERT_TRUE(request) << request.error().message;
  EXPECT_EQ(request->route(), "vision");
  const json messages = json::parse(request->messages_json());
  ASSERT_EQ(messages.size(), 2u);
  EXPECT_EQ(messages[0]["role"], "system");
  const json& parts = messages[1]["content"];
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0]["type"], "text");
  EXPECT_EQ(parts[0]["text"], "Is the blue ball inside the box?");
  EXPECT_EQ(parts[1]["type"], "image_url");
  EXPECT_EQ(parts[1]["image_url"]["url"].get<std::string>().rfind("data:image/jpeg;base64,/9j/", 0), 0u)
      << "a JPEG data URL";
  const json schema = json::parse(request->schema_json());
  EXPECT_EQ(schema["properties"]["answer"]["enum"], json::array({"yes", "no", "unsure"}));
  EXPECT_FALSE(make_vision_request("?", cv::Mat()));
}

LlmReply reply(bool ok, const std::string& content, const std::string& error = "") {
  LlmReply r;
  r.ok(ok);
  r.content(content);
  r.error(error);
  r.provider("openai");
  r.model("gpt-4o");
  return r;
}

TEST(VisionCheck, VerdictsAreReadAndBadAnswersRefused) {
  auto no = read_vision_reply(reply(true, R"({"answer": "no", "reason": "the ball lies on the floor left of the box"})"));
  ASSERT_TRUE(no) << no.error().message;
  EXPECT_EQ(no->answer, VisionVerdict::Answer::kNo);
  EXPECT_EQ(no->reason, "the ball lies on the floor left of the box");
  EXPECT_EQ(no->model, "openai:gpt-4o");
  auto yes = read_vision_reply(reply(true, R"({"answer": "yes", "reason": "inside"})"));
  ASSERT_TRUE(yes);
  EXPECT_EQ(yes->answer, VisionVerdict::Answer::kYes);
  auto maybe = read_vision_reply(reply(true, R"({"answer": "maybe", "reason": ""})"));
  ASSERT_FALSE(maybe);
  EXPECT_NE(maybe.error().message.find("'maybe', not yes, no or unsure"), std::string::npos);
  auto garbage = read_vision_reply(reply(true, "I think so"));
  ASSERT_FALSE(garbage);
  EXPECT_NE(garbage.error().message.find("I think so"), std::string::npos);
  auto down = read_vision_reply(reply(false, "", "no model configured for route vision"));
  ASSERT_FALSE(down);
  EXPECT_NE(down.error().message.find("no model configured for route vision"), std::string::npos);
}

}  // namespace
}  // namespace comuros::driver_sim
