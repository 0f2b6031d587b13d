#include "comuros/dds/reader_loop.h"

#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>

namespace comuros::dds {

namespace fdds = eprosima::fastdds::dds;

ReaderLoop::ReaderLoop(fdds::DataReader& reader, std::function<void()> drain)
    : reader_(reader), drain_(std::move(drain)) {
  fdds::StatusCondition& condition = reader_.get_statuscondition();
  condition.set_enabled_statuses(fdds::StatusMask::data_available());
  waitset_.attach_condition(condition);
  waitset_.attach_condition(stop_);
  waitset_.attach_condition(wake_);
  thread_ = std::thread([this] { run(); });
}

ReaderLoop::~ReaderLoop() {
  stopping_ = true;
  stop_.set_trigger_value(true);
  if (thread_.joinable()) thread_.join();
  waitset_.detach_condition(wake_);
  waitset_.detach_condition(stop_);
  waitset_.detach_condition(reader_.get_statuscondition());
}

void ReaderLoop::run() {
  fdds::ConditionSeq active;
  // Samples that arrived before the thread started are drained first.
  drain_();
  while (!stopping_) {
    // A bounded wait: besides never hanging shutdown on a lost trigger, the
    // periodic drain is load-bearing. With no timeout (tried once) the
    // multi-host rejoin test failed 4 runs of 4 (the rejoined robot's state
    // stayed unseen; not analysed further): something can sit in the reader
    // without a trigger, and the timeout bounds how long.
    waitset_.wait(active, eprosima::fastrtps::Duration_t(0, 200000000));
    if (stopping_) break;
    wake_.set_trigger_value(false);
    drain_();
  }
}

}  // namespace comuros::dds
