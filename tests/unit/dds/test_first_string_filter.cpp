// The first-string content filter: what it reads of a serialized sample, that
// every topic type starts with the string it is meant to read, and that a
// writer sends each filtered reader only its own samples.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "comuros/dds/first_string_filter.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/types.h"
#include "comuros/dds/writer.h"
#include "comuros/testing/isolation.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
using testing::eventually;

template <typename T>
std::vector<std::uint8_t> serialized(T sample) {
  typename dds::TypeSupportFor<T>::type support;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(support.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(support.serialize(&sample, &payload));
  return {payload.data, payload.data + payload.length};
}

template <typename T>
bool first_string_is(const T& sample, std::string_view value) {
  const std::vector<std::uint8_t> bytes = serialized(sample);
  return dds::first_string_equals(bytes.data(), static_cast<std::uint32_t>(bytes.size()), value);
}

// The filter's promise for one type: the string `set` writes is the one it reads.
template <typename T, typename Set>
void expect_leading_string(const char* type, Set set) {
  T sample;
  set(sample, "bot_7");
  EXPECT_TRUE(first_string_is(sample, "bot_7")) << type;
  EXPECT_FALSE(first_string_is(sample, "bot_70")) << type;
  EXPECT_FALSE(first_string_is(sample, "bot_")) << type;
  EXPECT_FALSE(first_string_is(sample, "")) << type;
}

template <typename T>
void expect_leading_header(const char* type) {
  expect_leading_string<T>(type, [](T& s, const char* v) {
    s.header().client_id(v);
    s.header().request_id("other");
  });
}

TEST(FirstStringFilter, EveryTopicTypeStartsWithTheStringTheFilterReads) {
  expect_leading_string<ChatMessage>("ChatMessage", [](auto& s, const char* v) { s.id(v); s.source("x"); });
  expect_leading_string<UserCommand>("UserCommand", [](auto& s, const char* v) { s.id(v); s.text("x"); });
  expect_leading_string<Plan>("Plan", [](auto& s, const char* v) { s.plan_id(v); });
  expect_leading_string<TaskAssignment>("TaskAssignment", [](auto& s, const char* v) { s.robot(v); s.assignment_id("x"); });
  expect_leading_string<TaskStatus>("TaskStatus", [](auto& s, const char* v) { s.task_id(v); s.robot("x"); });
  expect_leading_string<RobotState>("RobotState", [](auto& s, const char* v) { s.robot(v); s.type("x"); });
  expect_leading_string<ServiceStatus>("ServiceStatus", [](auto& s, const char* v) { s.name(v); s.kind("x"); });
  expect_leading_string<RawEvent>("RawEvent", [](auto& s, const char* v) { s.id(v); s.source("x"); });
  expect_leading_string<ClassifiedEvent>("ClassifiedEvent", [](auto& s, const char* v) { s.id(v); s.source("x"); });
  expect_leading_string<DriverFeedback>("DriverFeedback", [](auto& s, const char* v) { s.robot(v); s.goal_id("x"); });
  expect_leading_string<DriverCancel>("DriverCancel", [](auto& s, const char* v) { s.robot(v); s.goal_id("x"); });
  expect_leading_string<DriverState>("DriverState", [](auto& s, const char* v) { s.robot(v); });
  expect_leading_string<FormationState>("FormationState", [](auto& s, const char* v) { s.team(v); s.robot("x"); });
  expect_leading_string<WorldState>("WorldState", [](auto& s, const char* v) { s.world(v); });
  expect_leading_header<ChatHistoryRequest>("ChatHistoryRequest");
  expect_leading_header<ChatHistoryReply>("ChatHistoryReply");
  expect_leading_header<LlmRequest>("LlmRequest");
  expect_leading_header<LlmReply>("LlmReply");
  expect_leading_header<DriverGoal>("DriverGoal");
  expect_leading_header<DriverResult>("DriverResult");
  expect_leading_header<WorldCommand>("WorldCommand");
  expect_leading_header<WorldReply>("WorldReply");
}

TEST(FirstStringFilter, ReadsBothByteOrdersAndRefusesWhatItCannotTell) {
  // encapsulation, length 4 (with the NUL), "bot\0"
  std::vector<std::uint8_t> little = {0, 1, 0, 0, 4, 0, 0, 0, 'b', 'o', 't', 0};
  std::vector<std::uint8_t> big = {0, 0, 0, 0, 0, 0, 0, 4, 'b', 'o', 't', 0};
  EXPECT_TRUE(dds::first_string_equals(little.data(), 12, "bot"));
  EXPECT_TRUE(dds::first_string_equals(big.data(), 12, "bot"));
  EXPECT_FALSE(dds::first_string_equals(little.data(), 11, "bot"));  // the string runs past the payload
  EXPECT_FALSE(dds::first_string_equals(little.data(), 7, ""));      // no room for a length
  EXPECT_FALSE(dds::first_string_equals(nullptr, 0, ""));
  std::vector<std::uint8_t> parameter_list = little;
  parameter_list[1] = 3;  // PL_CDR_LE: not a plain struct
  EXPECT_FALSE(dds::first_string_equals(parameter_list.data(), 12, "bot"));
  std::vector<std::uint8_t> xcdr2 = little;
  xcdr2[1] = 0x11;  // CDR2_LE, a final type as another vendor may write it
  EXPECT_TRUE(dds::first_string_equals(xcdr2.data(), 12, "bot"));
  // D_CDR2_LE (appendable): a DHEADER with the size of what follows, then the string.
  std::vector<std::uint8_t> delimited = {0, 0x15, 0, 0, 8, 0, 0, 0, 4, 0, 0, 0, 'b', 'o', 't', 0};
  EXPECT_TRUE(dds::first_string_equals(delimited.data(), 16, "bot"));
  EXPECT_FALSE(dds::first_string_equals(delimited.data(), 11, "bot"));  // no room after the DHEADER
  std::vector<std::uint8_t> no_length = {0, 1, 0, 0, 0, 0, 0, 0};
  EXPECT_FALSE(dds::first_string_equals(no_length.data(), 8, ""));  // a CDR string has at least its NUL
  std::vector<std::uint8_t> huge = {0, 1, 0, 0, 0xff, 0xff, 0xff, 0xff, 'b', 'o', 't', 0};
  EXPECT_FALSE(dds::first_string_equals(huge.data(), 12, "bot"));
}

// Samples between participants of one process take Fast DDS's intraprocess
// path, where the reader filters; between processes the writer does. This
// test turns the intraprocess path off to see the writer's side.
class NoIntraprocess {
 public:
  NoIntraprocess() : saved_(eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings()) {
    eprosima::fastrtps::LibrarySettingsAttributes off = saved_;
    off.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(off);
  }
  ~NoIntraprocess() { eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(saved_); }

 private:
  eprosima::fastrtps::LibrarySettingsAttributes saved_;
};

// What a reader got, as "robot/assignment id".
struct Received {
  std::mutex mutex;
  std::vector<std::string> samples;
  bool got_warm_up() {
    std::lock_guard<std::mutex> lock(mutex);
    return !samples.empty();
  }
  // The samples after the warm-up.
  std::vector<std::string> measured() {
    std::lock_guard<std::mutex> lock(mutex);
    std::vector<std::string> out;
    for (const auto& s : samples)
      if (s.find("warm-up") == std::string::npos) out.push_back(s);
    return out;
  }
};

TEST(FirstStringFilter, TheWriterSendsEachFilteredReaderOnlyItsOwnSamples) {
  const NoIntraprocess no_intraprocess;
  const auto isolation = testing::make_isolation();
  dds::Participant writer_side(testing::participant_options(isolation, "task-manager"));
  dds::Participant reader_side(testing::participant_options(isolation, "agents"));
  dds::Writer<TaskAssignment> writer(writer_side, topics::kTaskAssignment);
  Received bot_1, bot_2, everyone;
  auto into = [](Received& received) {
    return [&received](const TaskAssignment& a) {
      std::lock_guard<std::mutex> lock(received.mutex);
      received.samples.push_back(a.robot() + "/" + a.assignment_id());
    };
  };
  using AssignmentReader = dds::Reader<TaskAssignment>;
  AssignmentReader first(reader_side, topics::kTaskAssignment, into(bot_1), {}, {}, AssignmentReader::FirstStringFilter{"bot_1"});
  AssignmentReader second(reader_side, topics::kTaskAssignment, into(bot_2), {}, {}, AssignmentReader::FirstStringFilter{"bot_2"});
  AssignmentReader all(reader_side, topics::kTaskAssignment, into(everyone));
  ASSERT_TRUE(writer.wait_for_readers(3, 10s));
  // Warm-up samples until every reader got one (a match is seen on one side
  // first), then until all are acknowledged: the filters' counts settle.
  ASSERT_TRUE(eventually(
      [&] {
        for (const char* robot : {"bot_1", "bot_2"}) {
          TaskAssignment warm_up;
          warm_up.robot(robot);
          warm_up.assignment_id("warm-up");
          (void)writer.write(warm_up);
        }
        return bot_1.got_warm_up() && bot_2.got_warm_up() && everyone.got_warm_up();
      },
      10s));
  ASSERT_TRUE(writer.wait_for_acknowledgments(5s));
  const std::uint64_t writer_before = writer_side.filter_evaluations();
  const std::uint64_t reader_before = reader_side.filter_evaluations();

  for (int i = 0; i < 5; ++i)
    for (const char* robot : {"bot_1", "bot_2", "bot_3"}) {
      TaskAssignment a;
      a.robot(robot);
      a.assignment_id(std::to_string(i));
      ASSERT_TRUE(writer.write(a));
    }
  ASSERT_TRUE(writer.wait_for_acknowledgments(5s));
  ASSERT_TRUE(eventually([&] { return everyone.measured().size() == 15; }, 10s));
  ASSERT_TRUE(eventually([&] { return bot_1.measured().size() >= 5 && bot_2.measured().size() >= 5; }, 10s));
  EXPECT_EQ(bot_1.measured(), (std::vector<std::string>{"bot_1/0", "bot_1/1", "bot_1/2", "bot_1/3", "bot_1/4"}));
  EXPECT_EQ(bot_2.measured(), (std::vector<std::string>{"bot_2/0", "bot_2/1", "bot_2/2", "bot_2/3", "bot_2/4"}));
  // The writer decided for both filtered readers (15 samples each); the
  // readers had nothing left to drop.
  EXPECT_EQ(writer_side.filter_evaluations() - writer_before, 30u);
  EXPECT_EQ(reader_side.filter_evaluations() - reader_before, 0u);
}

}  // namespace
}  // namespace comuros
