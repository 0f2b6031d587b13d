// Formation motion through three member drivers and an arm driver over an
// in-process world (LocalWorld, no DDS), the members sharing one in-process
// formation channel: the leader waits for its followers, the box comes along
// without the formation breaking, a follower that starts late is waited for,
// and the arm's push into the box is checked (and fails when deflected).
#include <gtest/gtest.h>

#include <future>
#include <optional>
#include <thread>

#include "comuros/driver_sim/driver.h"
#include "comuros/ids.h"
#include "comuros/perception/setup.h"
#include "comuros/scenario/scenario.h"
#include "comuros/world/local_world.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;

class LocalPort : public driver_sim::WorldPort {
 public:
  world::LocalWorld* world = nullptr;
  std::chrono::milliseconds delay{0};  // a starved process: every command goes out this much later
  Expected<WorldReply> call(const WorldCommand& command, std::chrono::milliseconds timeout) override {
    std::this_thread::sleep_for(delay);
    return world->call(command, timeout);
  }
};

// One channel shared by every member: what one publishes, all see.
class SharedFormation : public driver_sim::FormationPort {
 public:
  std::vector<driver_sim::FormationPort*> peers;
  void publish(const FormationState& state) override {
    for (auto* peer : peers) peer->update(state);
  }
};

// A vision model with a scripted verdict (or none: the gateway has no model).
class ScriptedVision : public driver_sim::VisionPort {
 public:
  std::optional<driver_sim::VisionVerdict> verdict;
  std::vector<std::string> questions;
  std::vector<cv::Size> frames;
  Expected<driver_sim::VisionVerdict> ask(const std::string& question, const cv::Mat& frame) override {
    questions.push_back(question);
    frames.push_back(frame.size());
    if (!verdict) return make_error(ErrorCode::kUnavailable, "no model configured for route vision");
    return *verdict;
  }
};

Arg point(const std::string& name, double x, double y) {
  Arg a;
  a.name(name);
  a.kind(ARG_POINT);
  a.x(x);
  a.y(y);
  return a;
}
Arg name(const std::string& arg, const std::string& value) {
  Arg a;
  a.name(arg);
  a.kind(ARG_STRING);
  a.text(value);
  return a;
}

class DriverFormation : public ::testing::TestWithParam<int> {
 protected:
  void start(const std::string& variant = "", std::chrono::milliseconds burger2_delay = 0ms, bool vlm = false) {
    auto loaded = scenario::load(std::string(COMUROS_SOURCE_DIR) + "/scenarios/formation_transport" +
                                 (variant.empty() ? "" : "#" + variant));
    ASSERT_TRUE(loaded) << loaded.error().message;
    scenario_ = *loaded;
    world_ = std::make_unique<world::LocalWorld>(scenario_, 5.0, [this](const WorldState& s) {
      port_.update(s);
      slow_port_.update(s);
    });
    port_.world = world_.get();
    slow_port_.world = world_.get();
    slow_port_.delay = burger2_delay;
    ASSERT_TRUE(port_.wait_newer(-1.0, 5s));
    for (const char* robot : {"waffle3", "burger1", "burger2", "x_arm"}) {
      const bool slow = std::string(robot) == "burger2";
      drivers_[robot] = std::make_unique<driver_sim::Driver>(scenario_, robot, slow ? slow_port_ : port_, nullptr);
    }
    for (const char* member : {"waffle3", "burger1", "burger2"}) {
      channels_[member] = std::make_unique<SharedFormation>();
      drivers_[member]->attach_formation(*channels_[member]);
    }
    for (auto& [robot, channel] : channels_) {
      for (auto& [other, peer] : channels_) channel->peers.push_back(peer.get());
    }
    drivers_["x_arm"]->set_event_sink([this](const RawEvent& e) { events_.push_back(e); });
    // The arm checks with its camera (rendered frames and the detector), as in the scenario.
    auto setup = perception::load_setup(scenario_, std::string(COMUROS_SOURCE_DIR) + "/scenarios/formation_transport/scenario.json",
                                        "x_arm");
    ASSERT_TRUE(setup) << setup.error().message;
    setup->config.vlm_check = vlm;
    drivers_["x_arm"]->attach_camera(perception::Observer(setup->scene, setup->config, "x_arm"));
    drivers_["x_arm"]->attach_vision(vision_);
  }
  void TearDown() override {
    drivers_.clear();
    if (world_) world_->stop();
  }
  std::future<DriverResult> submit(const std::string& robot, const std::string& primitive, std::vector<Arg> args) {
    auto promise = std::make_shared<std::promise<DriverResult>>();
    DriverGoal goal;
    goal.robot(robot);
    goal.goal_id(unique_id(robot + "-goal"));
    goal.primitive(primitive);
    goal.args(std::move(args));
    drivers_.at(robot)->submit(goal, [promise](DriverResult r) { promise->set_value(std::move(r)); });
    return promise->get_future();
  }
  // Every member runs the same primitive; `late` starts burger2 that much later.
  std::map<std::string, DriverResult> team_run(const std::string& primitive, const std::vector<Arg>& args,
                                               std::chrono::milliseconds late = 0ms) {
    std::map<std::string, std::future<DriverResult>> futures;
    for (const char* member : {"waffle3", "burger1"}) futures[member] = submit(member, primitive, args);
    std::this_thread::sleep_for(late);
    futures["burger2"] = submit("burger2", primitive, args);
    std::map<std::string, DriverResult> out;
    for (auto& [member, future] : futures) {
      EXPECT_EQ(future.wait_for(60s), std::future_status::ready) << member << " did not end";
      out[member] = future.get();
    }
    return out;
  }
  world::Entity entity(const std::string& n) {
    return *world_->with_world([&](world::World& w) { return w.entity(n); });
  }

  scenario::Scenario scenario_;
  LocalPort port_;
  LocalPort slow_port_;
  ScriptedVision vision_;
  std::unique_ptr<world::LocalWorld> world_;
  std::map<std::string, std::unique_ptr<SharedFormation>> channels_;
  std::map<std::string, std::unique_ptr<driver_sim::Driver>> drivers_;
  std::vector<RawEvent> events_;
};

TEST_F(DriverFormation, TheTeamBringsTheBoxToTheArmWaitingForALateMember) {
  start();
  const auto results = team_run("formation_go_to", {name("target", "x_arm")}, 800ms);
  for (const auto& [member, r] : results) EXPECT_EQ(r.code(), DRIVER_OK) << member << ": " << r.message();
  const world::Entity box = entity("box");
  EXPECT_EQ(box.support, "team1");  // the formation held together
  EXPECT_NEAR(box.x, 2.25, 0.05);
  EXPECT_NEAR(box.y, 1.2, 0.05);  // half a metre short of the arm
  EXPECT_TRUE(world_->with_world([](world::World& w) { return w.take_notes(); }).empty());
}

TEST_F(DriverFormation, TheLeaderWaitsForASlowFollowerInsteadOfDroppingTheLoad) {
  // burger2's commands reach the world 250 ms late (1.25 s simulated): alone it would
  // fall 0.5 m behind a leader driving on; the formation would break and drop the box.
  start("", 250ms);
  const auto results = team_run("formation_go_to", {name("target", "x_arm")});
  for (const auto& [member, r] : results) EXPECT_EQ(r.code(), DRIVER_OK) << member << ": " << r.message();
  EXPECT_EQ(entity("box").support, "team1");
  EXPECT_NEAR(entity("box").y, 1.2, 0.05);
  EXPECT_TRUE(world_->with_world([](world::World& w) { return w.take_notes(); }).empty());
}

TEST_F(DriverFormation, TheArmPushesTheBallIntoTheBoxAndTheTeamDeliversIt) {
  start();
  for (const auto& [member, r] : team_run("formation_go_to", {name("target", "x_arm")})) ASSERT_EQ(r.code(), DRIVER_OK) << member;
  DriverResult pushed = submit("x_arm", "push_into", {name("object", "ball"), name("into", "team1")}).get();
  ASSERT_EQ(pushed.code(), DRIVER_OK) << pushed.message();
  EXPECT_NE(pushed.message().find("(the camera: inside)"), std::string::npos) << pushed.message();
  EXPECT_TRUE(events_.empty());
  for (const auto& [member, r] : team_run("formation_carry_to", {name("object", "ball"), point("target", 4.0, 0.0)})) {
    EXPECT_EQ(r.code(), DRIVER_OK) << member << ": " << r.message();
  }
  const world::Entity ball = entity("ball");
  EXPECT_EQ(ball.support, "box");
  EXPECT_NEAR(ball.x, 4.0, 0.05);
  EXPECT_NEAR(ball.y, 0.0, 0.05);
}

TEST_F(DriverFormation, ADeflectedPushFailsAndReportsWhereTheBallLies) {
  start("ball-outside");
  for (const auto& [member, r] : team_run("formation_go_to", {name("target", "x_arm")})) ASSERT_EQ(r.code(), DRIVER_OK) << member;
  DriverResult pushed = submit("x_arm", "push_into", {name("object", "ball"), name("into", "team1")}).get();
  EXPECT_EQ(pushed.code(), DRIVER_FAILED);
  EXPECT_NE(pushed.message().find("did not land in box"), std::string::npos) << pushed.message();
  ASSERT_EQ(events_.size(), 1u);
  EXPECT_NE(events_[0].text().find("ball has not fallen into box"), std::string::npos) << events_[0].text();
  ASSERT_EQ(events_[0].observations().size(), 1u);
  EXPECT_EQ(events_[0].observations()[0].support(), "floor");
  EXPECT_NEAR(events_[0].observations()[0].y(), 0.75, 0.1);
  // The team cannot carry what is not in its box.
  const auto carried = team_run("formation_carry_to", {name("object", "ball"), point("target", 4.0, 0.0)});
  EXPECT_EQ(carried.at("waffle3").code(), DRIVER_FAILED);
  EXPECT_NE(carried.at("waffle3").message().find("not in team1's box"), std::string::npos);
}

TEST_F(DriverFormation, TheVisionModelHasTheLastWordOnTheCamerasFrame) {
  start("", 0ms, true);
  for (const auto& [member, r] : team_run("formation_go_to", {name("target", "x_arm")})) ASSERT_EQ(r.code(), DRIVER_OK) << member;
  // The detector sees the ball inside; the model, looking at the same frame, says it is on the rim.
  vision_.verdict = driver_sim::VisionVerdict{driver_sim::VisionVerdict::Answer::kNo, "the ball rests on the box's rim", "fake:vlm"};
  DriverResult pushed = submit("x_arm", "push_into", {name("object", "ball"), name("into", "team1")}).get();
  EXPECT_EQ(pushed.code(), DRIVER_FAILED) << pushed.message();
  EXPECT_NE(pushed.message().find("the VLM (fake:vlm) on the camera's frame: the ball rests on the box's rim"), std::string::npos)
      << pushed.message();
  ASSERT_EQ(vision_.questions.size(), 1u);
  EXPECT_NE(vision_.questions[0].find("Is the blue object (ball) inside the open box box"), std::string::npos) << vision_.questions[0];
  EXPECT_EQ(vision_.frames[0], cv::Size(480, 360));
  ASSERT_EQ(events_.size(), 1u);
  EXPECT_TRUE(events_[0].observations().empty()) << "the detector's 'inside' is not reported as where it is";
}

TEST_F(DriverFormation, WithoutAVisionModelTheDetectorDecidesAndSaysSo) {
  start("", 0ms, true);
  for (const auto& [member, r] : team_run("formation_go_to", {name("target", "x_arm")})) ASSERT_EQ(r.code(), DRIVER_OK) << member;
  DriverResult pushed = submit("x_arm", "push_into", {name("object", "ball"), name("into", "team1")}).get();
  EXPECT_EQ(pushed.code(), DRIVER_OK) << pushed.message();
  EXPECT_NE(pushed.message().find("the VLM check was unavailable: no model configured for route vision"), std::string::npos)
      << pushed.message();
  EXPECT_EQ(vision_.questions.size(), 1u);
}

}  // namespace
}  // namespace comuros
