// Typed writer over one topic of a Participant.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "comuros/dds/participant.h"
#include "comuros/dds/topic.h"
#include "comuros/dds/writer_events.h"
#include "comuros/errors.h"
#include "comuros/expected.h"

namespace comuros::dds {

template <typename T>
class Writer {
 public:
  Writer(Participant& participant, const TopicDef<T>& topic)
      : participant_(participant), topic_name_(topic.name) {
    eprosima::fastdds::dds::TypeSupport type(new typename TypeSupportFor<T>::type());
    auto& dds_topic = participant.topic(topic.name, type);
    eprosima::fastdds::dds::DataWriterQos qos = participant.publisher().get_default_datawriter_qos();
    apply(topic.qos, qos, participant.options().lease);
    writer_ = participant.publisher().create_datawriter(&dds_topic, qos);
    if (writer_ == nullptr) throw DdsError("cannot create a writer for topic " + topic_name_);
  }
  ~Writer() { participant_.publisher().delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Fast DDS reports resource limits by returning false, not by throwing.
  Status write(const T& sample) {
    if (!writer_->write(const_cast<T*>(&sample))) {
      return make_error(ErrorCode::kFailed, "DDS write on " + topic_name_ + " failed (resource limits?)");
    }
    return {};
  }

  // Marks the sample's instance (its key) as disposed for every reader.
  Status dispose(const T& sample) {
    if (writer_->dispose(const_cast<T*>(&sample), eprosima::fastrtps::rtps::c_InstanceHandle_Unknown) !=
        ReturnCode_t::RETCODE_OK) {
      return make_error(ErrorCode::kFailed, "DDS dispose on " + topic_name_ + " failed");
    }
    return {};
  }

  // `observer` runs whenever a reader matched or went away (on a Fast DDS
  // thread: see WriterEvents::observe_matches for what it must not do).
  void observe_matches(std::function<void()> observer) {
    events_.observe_matches(std::move(observer));
    writer_->set_listener(&events_, eprosima::fastdds::dds::StatusMask::publication_matched());
  }

  int matched_readers() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (matched_readers() < count) {
      if (std::chrono::steady_clock::now() >= until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  // Waits until every matched reliable reader acknowledged what was written.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    eprosima::fastrtps::Duration_t max_wait(static_cast<long double>(timeout.count()) / 1000.0L);
    return writer_->wait_for_acknowledgments(max_wait) == ReturnCode_t::RETCODE_OK;
  }

  const std::string& topic_name() const { return topic_name_; }

 private:
  Participant& participant_;
  std::string topic_name_;
  WriterEvents events_;  // outlives writer_ (deleted in the destructor's body)
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace comuros::dds
