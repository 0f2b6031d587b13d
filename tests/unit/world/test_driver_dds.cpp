// World simulation and simulated drivers on DDS, in this process (each node on
// its own participant, like separate processes), in an isolated domain and
// partition per test. Time runs 10x faster than real time.
#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "comuros/dds/driver_topic_readers.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/request_reply.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/driver_sim/node.h"
#include "comuros/ids.h"
#include "comuros/testing/isolation.h"
#include "comuros/world/node.h"
#include "driver_fixture.h"
#include "fixture_scenario.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
using GoalRequester = dds::Requester<DriverGoal, DriverResult>;

constexpr double kScale = 10.0;

using testing::point;
using testing::text;

DriverGoal goal(const std::string& robot, const std::string& primitive, std::vector<Arg> args,
                const std::string& id = "") {
  DriverGoal g;
  g.robot(robot);
  g.goal_id(id.empty() ? unique_id("goal") : id);
  g.primitive(primitive);
  g.args(std::move(args));
  return g;
}

class DriverSim : public ::testing::Test {
 protected:
  void SetUp() override {
    isolation_ = testing::make_isolation();
    world_participant_ = std::make_unique<dds::Participant>(testing::participant_options(isolation_, "world"));
    world_ = std::make_unique<world::WorldNode>(*world_participant_, scenario_, kScale);
    for (const char* robot : {"robot_dog", "waffle", "burger"}) {
      participants_.push_back(
          std::make_unique<dds::Participant>(testing::participant_options(isolation_, std::string("driver-") + robot)));
      drivers_.push_back(
          std::make_unique<driver_sim::DriverNode>(*participants_.back(), scenario_, robot, options_for(robot)));
    }
    client_participant_ = std::make_unique<dds::Participant>(testing::participant_options(isolation_, "client"));
    for (const char* robot : {"robot_dog", "waffle", "burger"}) {
      const topics::DriverTopics link = topics::driver_topics(robot);
      goals_[robot] = std::make_unique<GoalRequester>(*client_participant_, link.goal, link.result, "test");
      cancels_[robot] = std::make_unique<dds::Writer<DriverCancel>>(*client_participant_, link.cancel);
    }
    events_ = std::make_unique<dds::Reader<RawEvent>>(*client_participant_, topics::kRawEvent, [this](const RawEvent& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      events_seen_.push_back(e);
    });
    states_ = std::make_unique<dds::DriverTopicReaders<DriverState>>(
        *client_participant_, std::vector<std::string>{"robot_dog", "waffle", "burger"}, &topics::DriverTopics::state,
        [this](const DriverState& s) {
          std::lock_guard<std::mutex> lock(mutex_);
          driver_states_[s.robot()] = s;
        });
    for (auto& driver : drivers_) ASSERT_TRUE(driver->wait_for_world(10s));
    for (auto& [robot, writer] : cancels_) ASSERT_TRUE(writer->wait_for_readers(1, 10s)) << robot;
    ASSERT_TRUE(testing::eventually([&] { return events_->matched_writers() >= 1; }, 10s));
  }

  void TearDown() override {
    states_.reset();
    events_.reset();
    cancels_.clear();
    goals_.clear();
    drivers_.clear();  // cancels running goals while the world still answers
    participants_.clear();
    world_.reset();
    client_participant_.reset();
    world_participant_.reset();
  }

  // Each robot's driver options; the default is what a scenario without perception blocks gets.
  virtual driver_sim::NodeOptions options_for(const std::string&) { return {}; }

  // The goal goes to its robot's driver topics.
  Expected<DriverResult> call(const DriverGoal& g, std::chrono::milliseconds timeout) {
    return goals_.at(g.robot())->call(g, timeout);
  }
  bool send_cancel(const DriverCancel& c) { return static_cast<bool>(cancels_.at(c.robot())->write(c)); }

  DriverResult run(const DriverGoal& g, std::chrono::milliseconds timeout = 60s) {
    auto reply = call(g, timeout);
    EXPECT_TRUE(reply) << (reply ? "" : reply.error().message);
    return reply ? *reply : DriverResult{};
  }

  world::Entity entity(const std::string& name) {
    return world_->with_world([&](world::World& w) { return *w.entity(name); });
  }

  std::optional<DriverState> driver_state(const std::string& robot) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto found = driver_states_.find(robot);
    if (found == driver_states_.end()) return std::nullopt;
    return found->second;
  }

  scenario::Scenario scenario_ = testing::hardware_scenario();
  testing::Isolation isolation_;
  std::unique_ptr<dds::Participant> world_participant_;
  std::unique_ptr<world::WorldNode> world_;
  std::vector<std::unique_ptr<dds::Participant>> participants_;
  std::vector<std::unique_ptr<driver_sim::DriverNode>> drivers_;
  std::unique_ptr<dds::Participant> client_participant_;
  std::map<std::string, std::unique_ptr<GoalRequester>> goals_;
  std::map<std::string, std::unique_ptr<dds::Writer<DriverCancel>>> cancels_;
  std::unique_ptr<dds::Reader<RawEvent>> events_;
  std::unique_ptr<dds::DriverTopicReaders<DriverState>> states_;
  std::mutex mutex_;
  std::vector<RawEvent> events_seen_;
  std::map<std::string, DriverState> driver_states_;
};

TEST_F(DriverSim, WalkToAPointCompletes) {
  DriverResult result = run(goal("robot_dog", "walk_to", {point("target", 1.0, 0.5)}));
  EXPECT_EQ(result.code(), DRIVER_OK) << result.message();
  EXPECT_EQ(result.robot(), "robot_dog");
  const world::Entity dog = entity("robot_dog");
  EXPECT_NEAR(dog.x, 1.0, 1e-3);
  EXPECT_NEAR(dog.y, 0.5, 1e-3);
  // DriverState follows the world.
  EXPECT_TRUE(testing::eventually(
      [&] {
        auto s = driver_state("robot_dog");
        return s && std::abs(s->pose().x() - 1.0) < 1e-3 && s->battery() < 1.0 && s->carrying().size() == 1;
      },
      5s));
  auto s = driver_state("robot_dog");
  ASSERT_TRUE(s);
  ASSERT_FALSE(s->descriptors().empty());
  EXPECT_EQ(s->descriptors()[0].key(), "posture");
  EXPECT_EQ(s->descriptors()[0].value(), "standing");
}

// An idle world sleeps (docs/performance.md, "Idle wake-ups, session 7") but
// its simulated time keeps up with the wall clock, and a move sent after the
// idle time starts then (it takes its own time, not the slept time).
TEST_F(DriverSim, AnIdleWorldKeepsItsSimulatedTimeAndAMoveAfterItTakesItsOwnTime) {
  const auto sim_now = [&] { return world_->with_world([](world::World& w) { return w.sim_time(); }); };
  const auto wall_start = std::chrono::steady_clock::now();
  const double sim_start = sim_now();
  std::this_thread::sleep_for(1500ms);
  const double sim_slept = sim_now() - sim_start;
  const double wall_slept = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  // One tick (0.05 s simulated) either side at the ends of the interval.
  EXPECT_NEAR(sim_slept, wall_slept * kScale, 0.2) << "the idle world's simulated time drifted";
  const world::Entity before = entity("robot_dog");
  std::this_thread::sleep_for(1500ms);  // idle again: the move below arrives at a sleeping world
  const auto move_start = std::chrono::steady_clock::now();
  DriverResult result = run(goal("robot_dog", "walk_to", {point("target", before.x + 1.0, before.y)}));
  const double move_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - move_start).count();
  ASSERT_EQ(result.code(), DRIVER_OK) << result.message();
  EXPECT_NEAR(entity("robot_dog").x, before.x + 1.0, 1e-3);
  // 1 m takes 1 m / speed of simulated time. Had the slept time been stepped
  // after the move began, the dog would have covered the metre at once.
  const double speed = world::RobotParams::from_spec(*scenario_.robot("robot_dog")).speed_mps;
  EXPECT_GE(move_wall_s, 0.9 * (1.0 / speed) / kScale) << "the move jumped by the idle time";
}

TEST_F(DriverSim, RejectsUnknownPrimitivesWrongArgsAndRepeatsResultsByGoalId) {
  DriverResult unknown = run(goal("robot_dog", "fly", {}));
  EXPECT_EQ(unknown.code(), DRIVER_REJECTED);
  EXPECT_NE(unknown.message().find("walk_to(target"), std::string::npos) << unknown.message();
  DriverResult missing = run(goal("waffle", "pick", {}));
  EXPECT_EQ(missing.code(), DRIVER_REJECTED);
  EXPECT_NE(missing.message().find("pick(object"), std::string::npos) << missing.message();

  DriverGoal walk = goal("burger", "go_to", {point("target", 2.0, -0.7)});
  DriverResult first = run(walk);
  ASSERT_EQ(first.code(), DRIVER_OK) << first.message();
  // Move burger elsewhere, then repeat the first goal id: same result, no second execution.
  ASSERT_EQ(run(goal("burger", "go_to", {point("target", 2.0, -1.2)})).code(), DRIVER_OK);
  DriverResult again = run(walk);
  EXPECT_EQ(again.code(), DRIVER_OK);
  EXPECT_EQ(again.message(), first.message());
  EXPECT_NEAR(entity("burger").y, -1.2, 1e-3);
}

// Each robot's driver topics are its own: a goal naming another robot on
// them is a configuration error, refused with a message, and nothing moves.
TEST_F(DriverSim, AGoalNamingAnotherRobotOnARobotsTopicsIsRefused) {
  const world::Entity before = entity("burger");
  auto reply = goals_.at("robot_dog")->call(goal("burger", "go_to", {point("target", 2.0, -1.2)}), 10s);
  ASSERT_TRUE(reply) << reply.error().message;
  EXPECT_EQ(reply->code(), DRIVER_REJECTED);
  EXPECT_EQ(reply->message(), "a goal for robot 'burger' on comuros/driver/robot_dog/goal: not run");
  std::this_thread::sleep_for(300ms);
  EXPECT_DOUBLE_EQ(entity("burger").x, before.x);
  EXPECT_DOUBLE_EQ(entity("burger").y, before.y);
  EXPECT_FALSE(entity("robot_dog").moving);
}

TEST_F(DriverSim, CancelDuringALongWalkEndsQuicklyAndStopsTheRobot) {
  DriverGoal walk = goal("robot_dog", "walk_to", {point("target", 60.0, 0.0)});
  auto pending = std::async(std::launch::async, [&] { return call(walk, 60s); });
  ASSERT_TRUE(testing::eventually([&] { return entity("robot_dog").x > 0.3; }, 10s));
  // A second goal while busy is rejected.
  DriverResult busy = run(goal("robot_dog", "sit", {}));
  EXPECT_EQ(busy.code(), DRIVER_REJECTED);
  EXPECT_EQ(busy.message(), "busy with goal " + walk.goal_id());

  DriverCancel cancel;
  cancel.robot("robot_dog");
  cancel.reason("test says stop");
  const auto sent = std::chrono::steady_clock::now();
  ASSERT_TRUE(send_cancel(cancel));
  ASSERT_EQ(pending.wait_for(10s), std::future_status::ready);
  EXPECT_LT(std::chrono::steady_clock::now() - sent, 5s);
  auto result = pending.get();
  ASSERT_TRUE(result) << result.error().message;
  EXPECT_EQ(result->code(), DRIVER_CANCELLED);
  EXPECT_EQ(result->message(), "cancelled: test says stop");
  // The robot stopped.
  ASSERT_TRUE(testing::eventually([&] { return !entity("robot_dog").moving; }, 5s));
  const double x = entity("robot_dog").x;
  std::this_thread::sleep_for(300ms);
  EXPECT_DOUBLE_EQ(entity("robot_dog").x, x);
  EXPECT_LT(x, 59.0);

  // Resume continues to the same target.
  DriverGoal resume;
  resume.robot("robot_dog");
  resume.goal_id(unique_id("resume"));
  resume.primitive("walk_to");
  resume.resume(true);
  auto resumed = std::async(std::launch::async, [&] { return call(resume, 60s); });
  ASSERT_TRUE(testing::eventually([&] { return entity("robot_dog").x > x + 0.3; }, 10s));
  DriverCancel again;
  again.robot("robot_dog");
  again.goal_id(resume.goal_id());
  again.reason("enough");
  ASSERT_TRUE(send_cancel(again));
  ASSERT_EQ(resumed.wait_for(10s), std::future_status::ready);
  auto second = resumed.get();
  ASSERT_TRUE(second);
  EXPECT_EQ(second->code(), DRIVER_CANCELLED);
}

TEST_F(DriverSim, PlaceOnAStandingQuadrupedFailsWithTheReason) {
  ASSERT_EQ(run(goal("waffle", "go_to", {text("target", "bottle")})).code(), DRIVER_OK);
  DriverResult picked = run(goal("waffle", "pick", {text("object", "bottle")}));
  ASSERT_EQ(picked.code(), DRIVER_OK) << picked.message();
  ASSERT_EQ(run(goal("waffle", "go_to", {text("target", "robot_dog")})).code(), DRIVER_OK);
  DriverResult placed = run(goal("waffle", "place_on", {text("object", "bottle"), text("target", "robot_dog")}));
  EXPECT_EQ(placed.code(), DRIVER_FAILED);
  EXPECT_EQ(placed.message(),
            "robot_dog's carrier is 0.45 m high while standing; waffle's arm reaches 0.30 m: it must sit");
  EXPECT_EQ(entity("bottle").support, "held:waffle");
}

TEST_F(DriverSim, WatcherRaisesExactlyOneEventForADrop) {
  DriverResult carried =
      run(goal("robot_dog", "carry_to", {text("object", "green_object"), point("target", 4.0, 0.0)}));
  // The object fell on the way: the carry must not claim success.
  EXPECT_EQ(carried.code(), DRIVER_FAILED);
  EXPECT_NE(carried.message().find("green_object is no longer on my carrier"), std::string::npos)
      << carried.message();
  ASSERT_TRUE(testing::eventually(
      [&] {
        std::lock_guard<std::mutex> lock(mutex_);
        return !events_seen_.empty();
      },
      10s));
  std::this_thread::sleep_for(1s);  // would-be duplicates have time to arrive
  std::lock_guard<std::mutex> lock(mutex_);
  ASSERT_EQ(events_seen_.size(), 1u);
  const RawEvent& event = events_seen_[0];
  EXPECT_EQ(event.source(), "burger");
  EXPECT_NE(event.text().find("green_object fell from robot_dog onto the floor at ("), std::string::npos)
      << event.text();
  ASSERT_EQ(event.observations().size(), 1u);
  EXPECT_EQ(event.observations()[0].relation(), "fell");
  EXPECT_NEAR(event.observations()[0].x(), 1.25, 0.1);

  // carry_to refuses at the start now.
  DriverResult again =
      run(goal("robot_dog", "carry_to", {text("object", "green_object"), point("target", 4.0, 0.0)}));
  EXPECT_EQ(again.code(), DRIVER_FAILED);
  EXPECT_NE(again.message().find("not on my carrier"), std::string::npos) << again.message();
}

// The same drop, seen by burger's forward camera (renderer + detector) instead of ground truth.
class DriverSimCamera : public DriverSim {
 protected:
  driver_sim::NodeOptions options_for(const std::string& robot) override {
    driver_sim::NodeOptions options;
    if (robot != "burger") return options;
    const nlohmann::json root = {{"robots", {{"burger", {{"perception", "camera"}, {"camera", {{"view", "forward"}}}}}}}};
    auto setup = perception::make_setup(scenario_, root, robot, "test scenario");
    EXPECT_TRUE(setup) << setup.error().message;
    if (setup) options.perception = std::move(*setup);
    return options;
  }
};

TEST_F(DriverSimCamera, BurgersCameraSeesTheDropOnce) {
  DriverResult carried =
      run(goal("robot_dog", "carry_to", {text("object", "green_object"), point("target", 4.0, 0.0)}));
  EXPECT_EQ(carried.code(), DRIVER_FAILED);
  ASSERT_TRUE(testing::eventually(
      [&] {
        std::lock_guard<std::mutex> lock(mutex_);
        return !events_seen_.empty();
      },
      10s));
  std::this_thread::sleep_for(1s);
  std::lock_guard<std::mutex> lock(mutex_);
  ASSERT_EQ(events_seen_.size(), 1u);
  const RawEvent& event = events_seen_[0];
  EXPECT_EQ(event.source(), "burger");
  EXPECT_EQ(event.text().rfind("green_object fell from robot_dog onto the floor at (", 0), 0u) << event.text();
  ASSERT_EQ(event.observations().size(), 1u);
  const Observation& seen = event.observations()[0];
  EXPECT_EQ(seen.relation(), "fell");
  EXPECT_EQ(seen.support(), "floor");
  const world::Entity truth = entity("green_object");
  EXPECT_NEAR(seen.x(), truth.x, 0.05) << "the camera's estimate of where it lies";
  EXPECT_NEAR(seen.y(), truth.y, 0.05);
  EXPECT_LT(seen.confidence(), 1.0 + 1e-9);
}

TEST_F(DriverSim, FeedbackWhileRunningAndStoppingTheDriverCancelsItsGoal) {
  std::vector<DriverFeedback> feedback;
  dds::DriverTopicReaders<DriverFeedback> feedback_reader(
      *client_participant_, std::vector<std::string>{"robot_dog", "waffle", "burger"}, &topics::DriverTopics::feedback,
      [&](const DriverFeedback& f) {
        std::lock_guard<std::mutex> lock(mutex_);
        feedback.push_back(f);
      });
  ASSERT_TRUE(testing::eventually([&] { return feedback_reader.matched_writers() >= 3; }, 10s));
  DriverGoal walk = goal("robot_dog", "walk_to", {point("target", 60.0, 0.0)});
  auto pending = std::async(std::launch::async, [&] { return call(walk, 60s); });
  ASSERT_TRUE(testing::eventually(
      [&] {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& f : feedback) {
          if (f.goal_id() == walk.goal_id() && f.progress() > 0.0 && f.progress() < 1.0) return true;
        }
        return false;
      },
      10s));
  drivers_[0].reset();  // robot_dog's driver stops (as on SIGTERM)
  ASSERT_EQ(pending.wait_for(10s), std::future_status::ready);
  auto result = pending.get();
  ASSERT_TRUE(result) << result.error().message;
  EXPECT_EQ(result->code(), DRIVER_CANCELLED);
  EXPECT_EQ(result->message(), "cancelled: driver stopping");
  ASSERT_TRUE(testing::eventually([&] { return !entity("robot_dog").moving; }, 5s));
}

// The canonical experiment, driven by hand: drop, stop, sit, pick, load, stand, resume.
TEST_F(DriverSim, RecoveryAfterTheDropThenTheCarryResumes) {
  DriverGoal carry = goal("robot_dog", "carry_to", {text("object", "green_object"), point("target", 4.0, 0.0)});
  auto pending = std::async(std::launch::async, [&] { return call(carry, 60s); });
  ASSERT_TRUE(testing::eventually(
      [&] {
        std::lock_guard<std::mutex> lock(mutex_);
        return !events_seen_.empty();
      },
      10s));
  DriverCancel stop;
  stop.robot("robot_dog");
  stop.reason("green_object fell");
  ASSERT_TRUE(send_cancel(stop));
  ASSERT_EQ(pending.wait_for(10s), std::future_status::ready);
  auto cancelled = pending.get();
  ASSERT_TRUE(cancelled);
  // Cancelled, or (on a very slow machine) it reached the target first and failed honestly.
  if (cancelled->code() != DRIVER_CANCELLED) {
    ASSERT_EQ(cancelled->code(), DRIVER_FAILED) << cancelled->message();
    GTEST_SKIP() << "the carry ended before the cancel arrived";
  }
  ASSERT_EQ(run(goal("robot_dog", "sit", {})).code(), DRIVER_OK);
  ASSERT_EQ(run(goal("waffle", "go_to", {text("target", "green object")})).code(), DRIVER_OK);
  DriverResult picked = run(goal("waffle", "pick", {text("object", "green_object")}));
  ASSERT_EQ(picked.code(), DRIVER_OK) << picked.message();
  ASSERT_EQ(run(goal("waffle", "go_to", {text("target", "robot_dog")})).code(), DRIVER_OK);
  DriverResult placed =
      run(goal("waffle", "place_on", {text("object", "green_object"), text("target", "robot_dog")}));
  ASSERT_EQ(placed.code(), DRIVER_OK) << placed.message();
  ASSERT_EQ(run(goal("robot_dog", "stand", {})).code(), DRIVER_OK);
  DriverGoal resume;
  resume.robot("robot_dog");
  resume.goal_id(unique_id("resume"));
  resume.primitive("carry_to");
  resume.resume(true);
  DriverResult resumed = run(resume);
  EXPECT_EQ(resumed.code(), DRIVER_OK) << resumed.message();
  const world::Entity dog = entity("robot_dog");
  EXPECT_NEAR(dog.x, 4.0, 1e-3);
  EXPECT_EQ(entity("green_object").support, "robot_dog");
  std::lock_guard<std::mutex> lock(mutex_);
  EXPECT_EQ(events_seen_.size(), 1u);
}

TEST_F(DriverSim, FindReportsThePositionOrNotSeen) {
  DriverResult found = run(goal("burger", "find", {text("object", "green_object")}));
  ASSERT_EQ(found.code(), DRIVER_OK) << found.message();
  ASSERT_FALSE(found.values().empty());
  EXPECT_EQ(found.values()[0].kind(), ARG_POINT);
  EXPECT_NEAR(found.values()[0].x(), 0.0, 1e-6);
  DriverResult missing = run(goal("burger", "find", {text("object", "bottle")}));
  EXPECT_EQ(missing.code(), DRIVER_FAILED);
  EXPECT_NE(missing.message().find("not seen"), std::string::npos);
}

}  // namespace
}  // namespace comuros
