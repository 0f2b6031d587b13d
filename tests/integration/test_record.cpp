// comuros record / comuros play: samples written on one domain are recorded
// with their timing, and played into a fresh domain in the same order with
// the same spacing (scaled by --rate).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "comuros/clock.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/ids.h"
#include "comuros/process/process_group.h"
#include "comuros/record/recording_file.h"
#include "comuros/record/topic_registry.h"
#include "comuros/testing/isolation.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

constexpr const char* kWarmUp = "warm-up";
constexpr size_t kScripted = 6;
constexpr size_t kRecorded = kScripted + 3;  // and one warm-up sample per topic

struct Seen {
  std::string what;  // "topic:content"
  Clock::time_point at;
};

// Readers of the three test topics on one domain/partition, in arrival order.
class Observer {
 public:
  explicit Observer(const testing::Isolation& isolation)
      : participant_(testing::participant_options(isolation, "test-record-observer")),
        chat_(participant_, topics::kChat, [this](const ChatMessage& m) { add("chat:" + m.text()); }),
        events_(participant_, topics::kRawEvent, [this](const RawEvent& e) { add("event:" + e.text()); }),
        robots_(participant_, topics::kRobotState,
                [this](const RobotState& s) { add("robot:" + s.robot() + "@" + std::to_string(static_cast<int>(s.pose().x()))); }) {}

  std::vector<Seen> seen() {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_;
  }

 private:
  void add(const std::string& what) {
    if (what.find(kWarmUp) != std::string::npos) return;  // only the timed script matters here
    std::lock_guard<std::mutex> lock(mutex_);
    seen_.push_back({what, Clock::now()});
  }
  dds::Participant participant_;
  std::mutex mutex_;
  std::vector<Seen> seen_;
  dds::Reader<ChatMessage> chat_;
  dds::Reader<RawEvent> events_;
  dds::Reader<RobotState> robots_;
};

class RecordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    source_ = testing::make_isolation();
    work_ = fs::temp_directory_path() / ("comuros-record-" + unique_id("t"));
    fs::create_directories(work_);
    group_ = std::make_unique<process::ProcessGroup>(work_ / "logs");
    file_ = work_ / "session.rec";
  }
  void TearDown() override {
    group_->stop();
    std::error_code ignored;
    fs::remove_all(work_, ignored);
  }

  // Another domain and partition: playing must not depend on the recording's.
  testing::Isolation fresh() const {
    return {source_.domain_id + 1 < 230 ? source_.domain_id + 1 : 100, unique_id("play")};
  }
  static std::map<std::string, std::string> env_for(const testing::Isolation& isolation) {
    return {{"COMUROS_DOMAIN", std::to_string(isolation.domain_id)}, {"COMUROS_PARTITION", isolation.partition}};
  }
  std::pair<int, std::string> run(const std::vector<std::string>& args, const testing::Isolation& isolation) {
    process::ProcessGroup one(work_ / "logs");
    auto child = one.start({"cli-" + unique_id(args.front()), fs::path(COMUROS_BIN_DIR) / "comuros", args, env_for(isolation)});
    if (!child) return {-1, child.error().message};
    int status = -1;
    testing::eventually([&] {
      const auto exited = one.reap();
      if (!exited.empty()) status = exited.front().second;
      return !exited.empty();
    }, 60s);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read(child->log)};
  }

  // Records the scripted samples; returns what was sent, with the send times.
  std::vector<Seen> record_script() {
    auto recorder = group_->start({"record", fs::path(COMUROS_BIN_DIR) / "comuros",
                                   {"record", file_.string(), "--topics", "comuros/chat,comuros/event/raw,comuros/robot_state"},
                                   env_for(source_)});
    EXPECT_TRUE(recorder) << recorder.error().message;
    if (!recorder) return {};
    dds::Participant participant(testing::participant_options(source_, "test-record-source"));
    dds::Writer<ChatMessage> chat(participant, topics::kChat);
    dds::Writer<RawEvent> events(participant, topics::kRawEvent);
    dds::Writer<RobotState> robots(participant, topics::kRobotState);
    EXPECT_TRUE(chat.wait_for_readers(1, 20s) && events.wait_for_readers(1, 20s) && robots.wait_for_readers(1, 20s))
        << read(recorder->log);
    // Matching is not symmetric: the writer may see the recorder's reader before
    // that reader sees the writer. A warm-up sample per topic, acknowledged,
    // proves both directions are up before the timed script starts.
    {
      ChatMessage message;
      message.id(unique_id("chat"));
      message.text(kWarmUp);
      RawEvent event;
      event.id(unique_id("event"));
      event.text(kWarmUp);
      RobotState state;
      state.robot(kWarmUp);
      EXPECT_TRUE(chat.write(message) && events.write(event) && robots.write(state));
      EXPECT_TRUE(chat.wait_for_acknowledgments(10s) && events.wait_for_acknowledgments(10s) &&
                  robots.wait_for_acknowledgments(10s));
    }
    // Distinct gaps (250 .. 500 ms), so order and spacing errors both show.
    struct Step {
      std::chrono::milliseconds at;
      std::string kind;
      std::string text;
      double x;
    };
    const std::vector<Step> script{{0ms, "chat", "c0", 0},     {250ms, "robot", "waffle", 1}, {600ms, "event", "e0", 0},
                                   {1000ms, "chat", "c1", 0},  {1350ms, "robot", "waffle", 2}, {1850ms, "event", "e1", 0}};
    std::vector<Seen> sent;
    const auto start = Clock::now();
    for (const Step& step : script) {
      std::this_thread::sleep_until(start + step.at);
      if (step.kind == "chat") {
        ChatMessage message;
        message.id(unique_id("chat"));
        message.role(CHAT_USER);
        message.source("test");
        message.text(step.text);
        message.stamp(wall_now_s());
        EXPECT_TRUE(chat.write(message));
        sent.push_back({"chat:" + step.text, Clock::now()});
      } else if (step.kind == "event") {
        RawEvent event;
        event.id(unique_id("event"));
        event.source("test");
        event.text(step.text);
        event.stamp(wall_now_s());
        EXPECT_TRUE(events.write(event));
        sent.push_back({"event:" + step.text, Clock::now()});
      } else {
        RobotState state;
        state.robot(step.text);
        state.pose().x(step.x);
        EXPECT_TRUE(robots.write(state));
        sent.push_back({"robot:" + step.text + "@" + std::to_string(static_cast<int>(step.x)), Clock::now()});
      }
    }
    EXPECT_TRUE(chat.wait_for_acknowledgments(5s) && events.wait_for_acknowledgments(5s) &&
                robots.wait_for_acknowledgments(5s));
    // Ctrl-C ends a recording.
    EXPECT_EQ(kill(recorder->pid, SIGINT), 0);
    int status = -1;
    EXPECT_TRUE(testing::eventually([&] {
      const auto exited = group_->reap();
      if (!exited.empty()) status = exited.front().second;
      return !exited.empty();
    }, 10s));
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read(recorder->log);
    EXPECT_NE(read(recorder->log).find(std::to_string(kRecorded) + " samples in"), std::string::npos) << read(recorder->log);
    return sent;
  }

  // Plays the file into a fresh domain and returns what arrived there.
  std::vector<Seen> play(const std::vector<std::string>& extra) {
    const testing::Isolation target = fresh();
    Observer observer(target);
    std::vector<std::string> args{"play", file_.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto played = run(args, target);
    EXPECT_EQ(played.first, 0) << played.second;
    EXPECT_NE(played.second.find(std::to_string(kRecorded) + " samples published"), std::string::npos) << played.second;
    testing::eventually([&] { return observer.seen().size() >= kScripted; }, 5s);
    return observer.seen();
  }

  static std::vector<std::string> order(const std::vector<Seen>& seen) {
    std::vector<std::string> out;
    for (const Seen& item : seen) out.push_back(item.what);
    return out;
  }
  static double gap_ms(const std::vector<Seen>& seen, size_t i) {
    return std::chrono::duration<double, std::milli>(seen[i].at - seen[i - 1].at).count();
  }

  testing::Isolation source_;
  fs::path work_;
  fs::path file_;
  std::unique_ptr<process::ProcessGroup> group_;
};

constexpr double kToleranceMs = 60;

TEST_F(RecordTest, PlayRepublishesInOrderWithTheOriginalTiming) {
  const auto sent = record_script();
  ASSERT_EQ(sent.size(), kScripted);

  auto recording = record::read_recording(file_);
  ASSERT_TRUE(recording) << recording.error().message;
  EXPECT_TRUE(recording->warning.empty()) << recording->warning;
  ASSERT_EQ(recording->samples.size(), kRecorded);
  EXPECT_EQ(recording->header.partition(), source_.partition);
  ASSERT_EQ(recording->header.topics_size(), 3);
  EXPECT_EQ(recording->header.topics(0).type(), "comuros::ChatMessage");
  const auto& samples = recording->samples;
  for (size_t i = 1; i < kScripted; ++i) {
    const size_t at = kRecorded - kScripted + i;  // after the warm-ups
    const double recorded = static_cast<double>(samples[at].offset_ns() - samples[at - 1].offset_ns()) / 1e6;
    EXPECT_NEAR(recorded, gap_ms(sent, i), kToleranceMs) << "receive times are recorded, sample " << i;
  }

  const auto played = play({});
  ASSERT_EQ(order(played), order(sent));
  for (size_t i = 1; i < played.size(); ++i) EXPECT_NEAR(gap_ms(played, i), gap_ms(sent, i), kToleranceMs) << "gap " << i;

  const auto doubled = play({"--rate", "2"});
  ASSERT_EQ(order(doubled), order(sent));
  for (size_t i = 1; i < doubled.size(); ++i) {
    EXPECT_NEAR(gap_ms(doubled, i), gap_ms(sent, i) / 2, kToleranceMs) << "gap " << i << " at twice the speed";
  }
}

TEST_F(RecordTest, ACutOffFileKeepsItsCompleteSamples) {
  ASSERT_EQ(record_script().size(), kScripted);
  fs::resize_file(file_, fs::file_size(file_) - 3);
  auto recording = record::read_recording(file_);
  ASSERT_TRUE(recording) << recording.error().message;
  EXPECT_EQ(recording->samples.size(), kRecorded - 1);
  EXPECT_NE(recording->warning.find("cut short or damaged; kept the " + std::to_string(kRecorded - 1) + " samples before it"),
            std::string::npos)
      << recording->warning;
}

TEST_F(RecordTest, BadInputIsAClearError) {
  auto no_topics = run({"record", file_.string()}, source_);
  EXPECT_EQ(no_topics.first, 2);
  EXPECT_NE(no_topics.second.find("give either --topics TOPIC,... or --all"), std::string::npos) << no_topics.second;
  auto unknown = run({"record", file_.string(), "--topics", "comuros/chat,comuros/nope"}, source_);
  EXPECT_EQ(unknown.first, 2);
  EXPECT_NE(unknown.second.find("'comuros/nope' is not a topic of this system (topics: comuros/chat,"), std::string::npos)
      << unknown.second;
  auto missing = run({"play", (work_ / "nowhere.rec").string()}, source_);
  EXPECT_EQ(missing.first, 1);
  EXPECT_NE(missing.second.find("nowhere.rec: cannot open the recording"), std::string::npos) << missing.second;
  std::ofstream(work_ / "garbage.rec") << "hello, not a recording";
  auto garbage = run({"play", (work_ / "garbage.rec").string()}, source_);
  EXPECT_EQ(garbage.first, 1);
  EXPECT_NE(garbage.second.find("not a comuros recording"), std::string::npos) << garbage.second;
  auto rate = run({"play", file_.string(), "--rate", "0"}, source_);
  EXPECT_EQ(rate.first, 2);
  EXPECT_NE(rate.second.find("--rate '0'"), std::string::npos) << rate.second;
}

// The driver topics are per robot: found by name, typed, and named in the
// list an error message gives.
TEST(TopicRegistry, FindsEachRobotsDriverTopicsByName) {
  const record::TopicEntry* goal = record::find_topic("comuros/driver/waffle/goal");
  ASSERT_NE(goal, nullptr);
  EXPECT_EQ(goal->name, "comuros/driver/waffle/goal");
  EXPECT_EQ(goal->type, "comuros::DriverGoal");
  EXPECT_EQ(record::find_topic("comuros/driver/waffle/goal"), goal) << "made once, then kept";
  const record::TopicEntry* agent = record::find_topic("comuros/driver/bot_007/agent");
  ASSERT_NE(agent, nullptr);
  EXPECT_EQ(agent->type, "comuros::RobotState");
  EXPECT_EQ(record::find_topic("comuros/driver/goal"), nullptr) << "the shared driver topics are gone";
  EXPECT_EQ(record::find_topic("comuros/driver/waffle/nope"), nullptr);
  EXPECT_NE(record::topic_names().find("comuros/driver/<robot>/{goal,"), std::string::npos) << record::topic_names();
}

}  // namespace
}  // namespace comuros
