// The robots' VLM check end to end: the driver's vision request through the real
// gateway process to a fake OpenAI-compatible provider over real HTTP, and the
// verdict read back; without a vision model the check says why.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "comuros/driver_sim/vision_check.h"
#include "comuros/fake_llm/fake_llm_server.h"
#include "gateway_harness.h"

namespace comuros::gateway {
namespace {

using namespace std::chrono_literals;
using fake_llm::FakeLlmServer;
using fake_llm::Step;
using testing::GatewayHarness;

TEST(VisionRoute, TheFrameAndQuestionReachTheModelAndTheVerdictComesBack) {
  Step answer;
  answer.content = R"({"answer": "no", "reason": "the blue ball lies on the floor below the box"})";
  FakeLlmServer fake({{}, answer, 4});
  GatewayHarness harness;
  harness.start_gateway(harness.config({{"vision", {"openai:gpt-4o-test@" + fake.openai_base()}}}));
  const cv::Mat frame(360, 480, CV_8UC3, cv::Scalar(128, 128, 128));
  auto request = driver_sim::make_vision_request("Is the blue object (ball) inside the open box?", frame);
  ASSERT_TRUE(request) << request.error().message;
  auto reply = harness.client().call(*request, 20s);
  ASSERT_TRUE(reply) << reply.error().message << "\n" << harness.gateway_log();
  auto verdict = driver_sim::read_vision_reply(*reply);
  ASSERT_TRUE(verdict) << verdict.error().message;
  EXPECT_EQ(verdict->answer, driver_sim::VisionVerdict::Answer::kNo);
  EXPECT_EQ(verdict->reason, "the blue ball lies on the floor below the box");
  ASSERT_TRUE(fake.wait_for_requests(1, 5s));
  const auto requests = fake.requests();
  const auto& body = requests.front().body;
  const auto& parts = body["messages"][1]["content"];
  ASSERT_TRUE(parts.is_array()) << body.dump();
  EXPECT_EQ(parts[0]["text"], "Is the blue object (ball) inside the open box?");
  EXPECT_EQ(parts[1]["image_url"]["url"].get<std::string>().rfind("data:image/jpeg;base64,", 0), 0u);
  EXPECT_TRUE(body.contains("response_format")) << "structured output asked for";
}

TEST(VisionRoute, WithoutAVisionModelTheCheckSaysWhy) {
  GatewayHarness harness;
  harness.start_gateway(harness.config({{"planner", {"builtin"}}}));
  const cv::Mat frame(36, 48, CV_8UC3, cv::Scalar(0, 0, 0));
  auto request = driver_sim::make_vision_request("Is it inside?", frame);
  ASSERT_TRUE(request);
  auto reply = harness.client().call(*request, 20s);
  ASSERT_TRUE(reply) << reply.error().message;
  auto verdict = driver_sim::read_vision_reply(*reply);
  ASSERT_FALSE(verdict);
  EXPECT_NE(verdict.error().message.find("the vision model did not answer"), std::string::npos) << verdict.error().message;
}

}  // namespace
}  // namespace comuros::gateway
