// The thread behind every Reader: waits on a WaitSet (never in a listener, so
// slow callbacks do not stall the middleware) and drains the reader.
#pragma once

#include <atomic>
#include <functional>
#include <thread>

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>

namespace eprosima::fastdds::dds {
class DataReader;
}

namespace comuros::dds {

class ReaderLoop {
 public:
  // `drain` is called on the loop's thread whenever data or instance changes are available.
  ReaderLoop(eprosima::fastdds::dds::DataReader& reader, std::function<void()> drain);
  ~ReaderLoop();  // stops and joins
  // Drain now rather than at the next poll (any thread).
  void wake() { wake_.set_trigger_value(true); }
  ReaderLoop(const ReaderLoop&) = delete;
  ReaderLoop& operator=(const ReaderLoop&) = delete;

 private:
  void run();

  eprosima::fastdds::dds::DataReader& reader_;
  std::function<void()> drain_;
  eprosima::fastdds::dds::WaitSet waitset_;
  eprosima::fastdds::dds::GuardCondition stop_;
  eprosima::fastdds::dds::GuardCondition wake_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace comuros::dds
