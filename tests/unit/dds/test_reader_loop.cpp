// ReaderLoop wakes for data and writer events only: no periodic drain while
// idle (docs/performance.md, "Idle wake-ups, session 7").
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "comuros/dds/participant.h"
#include "comuros/dds/qos.h"
#include "comuros/dds/reader_loop.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/types.h"
#include "comuros/dds/writer.h"
#include "comuros/testing/isolation.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
using testing::eventually;
namespace fdds = eprosima::fastdds::dds;

// A raw DataReader on the chat topic with the topic's QoS, and a loop whose
// drain takes every sample (as Reader's does) and counts its calls.
class LoopedReader {
 public:
  explicit LoopedReader(dds::Participant& participant, std::function<void(const std::string&)> on_text = {})
      : participant_(participant), on_text_(std::move(on_text)) {
    fdds::TypeSupport type(new typename dds::TypeSupportFor<ChatMessage>::type());
    auto& topic = participant.topic(topics::kChat.name, type);
    fdds::DataReaderQos qos = participant.subscriber().get_default_datareader_qos();
    dds::apply(topics::kChat.qos, qos, participant.options().lease);
    reader_ = participant.subscriber().create_datareader(&topic, qos);
    if (reader_ == nullptr) throw std::runtime_error("cannot create the test's data reader");
    loop_ = std::make_unique<dds::ReaderLoop>(*reader_, [this] { drain(); });
  }
  ~LoopedReader() {
    loop_.reset();
    participant_.subscriber().delete_datareader(reader_);
  }
  int drains() const { return drains_; }
  std::vector<std::string> texts() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return texts_;
  }
  dds::ReaderLoop& loop() { return *loop_; }

 private:
  void drain() {
    ++drains_;
    ChatMessage message;
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&message, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        texts_.push_back(message.text());
      }
      if (on_text_) on_text_(message.text());
    }
  }

  dds::Participant& participant_;
  std::function<void(const std::string&)> on_text_;
  fdds::DataReader* reader_ = nullptr;
  std::atomic<int> drains_{0};
  mutable std::mutex mutex_;
  std::vector<std::string> texts_;
  std::unique_ptr<dds::ReaderLoop> loop_;
};

ChatMessage line(const std::string& text) {
  ChatMessage message;
  message.id(text);
  message.text(text);
  return message;
}

TEST(ReaderLoop, AnIdleLoopDoesNotDrain) {
  const auto isolation = testing::make_isolation();
  dds::Participant participant(testing::participant_options(isolation, "idle-loop"));
  LoopedReader reader(participant);
  ASSERT_TRUE(eventually([&] { return reader.drains() >= 1; }, 5s));  // the first drain, at start
  const int before = reader.drains();
  std::this_thread::sleep_for(1500ms);
  // With the former 200 ms bounded wait this was 7 or 8 drains.
  EXPECT_EQ(reader.drains(), before) << "the loop drained with nothing to do";
}

TEST(ReaderLoop, ASampleWrittenWhileTheDrainIsBusyIsDeliveredWithoutAPeriodicDrain) {
  const auto isolation = testing::make_isolation();
  dds::Participant participant(testing::participant_options(isolation, "busy-loop"));
  std::mutex mutex;
  std::condition_variable changed;
  bool first_seen = false;
  bool release = false;
  LoopedReader reader(participant, [&](const std::string& text) {
    if (text != "first") return;
    std::unique_lock<std::mutex> lock(mutex);
    first_seen = true;
    changed.notify_all();
    changed.wait(lock, [&] { return release; });  // busy: the second sample arrives meanwhile
  });
  // Whatever fails below, the blocked callback is released before the loop is joined.
  struct Release {
    std::mutex& mutex;
    std::condition_variable& changed;
    bool& release;
    ~Release() {
      {
        std::lock_guard<std::mutex> lock(mutex);
        release = true;
      }
      changed.notify_all();
    }
  } release_at_end{mutex, changed, release};
  dds::Writer<ChatMessage> writer(participant, topics::kChat);
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  ASSERT_TRUE(writer.write(line("first")));
  {
    std::unique_lock<std::mutex> lock(mutex);
    ASSERT_TRUE(changed.wait_for(lock, 10s, [&] { return first_seen; }));
  }
  ASSERT_TRUE(writer.write(line("second")));
  ASSERT_TRUE(writer.wait_for_acknowledgments(5s));  // it is in the reader's history now
  {
    std::lock_guard<std::mutex> lock(mutex);
    release = true;
  }
  changed.notify_all();
  ASSERT_TRUE(eventually([&] { return reader.texts().size() == 2; }, 5s)) << "the second sample was never taken";
  EXPECT_EQ(reader.texts()[1], "second");
  // And one written after everything was taken wakes the idle loop too.
  ASSERT_TRUE(writer.write(line("third")));
  ASSERT_TRUE(eventually([&] { return reader.texts().size() == 3; }, 5s)) << "the third sample was never taken";
}

TEST(ReaderLoop, AfterAWriterEventItDrainsForAWindowAndThenSleepsAgain) {
  const auto isolation = testing::make_isolation();
  dds::Participant participant(testing::participant_options(isolation, "woken-loop"));
  LoopedReader reader(participant);
  ASSERT_TRUE(eventually([&] { return reader.drains() >= 1; }, 5s));
  const int before = reader.drains();
  reader.loop().wake();
  std::this_thread::sleep_for(dds::ReaderLoop::kWriterEventWindow + 1500ms);
  const int after_window = reader.drains();
  // At once for the event, then every kWriterEventPoll within the window.
  EXPECT_GE(after_window - before, 3);
  EXPECT_LE(after_window - before,
            1 + static_cast<int>(dds::ReaderLoop::kWriterEventWindow / dds::ReaderLoop::kWriterEventPoll) + 1);
  std::this_thread::sleep_for(1000ms);
  EXPECT_EQ(reader.drains(), after_window) << "still draining after the window";
  EXPECT_EQ(reader.loop().untriggered_drains(), 0u);  // nothing was written
}

}  // namespace
}  // namespace comuros
