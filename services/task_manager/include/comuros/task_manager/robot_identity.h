// With DDS-Security on, one robot must not speak for another: the task
// manager accepts a RobotState or TaskStatus about robot R only when its
// writer authenticated as agent.R (docs/security.md). DDS permissions cannot
// express this (they grant per topic and partition, not per key), but the
// authenticated identity is visible in every sample: PKI-DH derives the first
// 47 bits of a participant's GUID from the SHA-256 of its certificate's
// subject name, and the handshake rejects a participant whose GUID does not
// come from its certificate.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "comuros/dds/participant.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/reader_loop.h"
#include "comuros/dds/topic.h"
#include "comuros/errors.h"

namespace comuros::task_manager {

using GuidPrefixBytes = std::array<uint8_t, 12>;

class RobotIdentities {
 public:
  // Nobody is checked (security off).
  RobotIdentities() = default;
  // Reads <security_dir>/agent.<robot>/cert.pem for every robot. Throws
  // ConfigError naming the file when one is missing or not a certificate.
  static RobotIdentities load(const std::filesystem::path& security_dir, const std::vector<std::string>& robots);
  // The GUID prefix bits PKI-DH gives a participant with this certificate.
  static std::array<uint8_t, 6> prefix_of_certificate(const std::filesystem::path& cert_pem);

  bool enabled() const { return enabled_; }
  // True when security is off, or the writer is robot's own agent.
  bool may_speak_for(const GuidPrefixBytes& writer, const std::string& robot) const;

 private:
  bool enabled_ = false;
  std::map<std::string, std::array<uint8_t, 6>> prefixes_;
};

// Like dds::Reader, but it also hands the callback the writer's GUID prefix.
template <typename T>
class IdentifiedReader {
 public:
  using SampleCallback = std::function<void(const T&, const GuidPrefixBytes& writer)>;
  using GoneCallback = std::function<void(const T& key, dds::InstanceGone why)>;

  IdentifiedReader(dds::Participant& participant, const dds::TopicDef<T>& topic, SampleCallback on_sample,
                   GoneCallback on_gone = {})
      : participant_(participant), on_sample_(std::move(on_sample)), on_gone_(std::move(on_gone)) {
    eprosima::fastdds::dds::TypeSupport type(new typename dds::TypeSupportFor<T>::type());
    auto& dds_topic = participant.topic(topic.name, type);
    eprosima::fastdds::dds::DataReaderQos qos = participant.subscriber().get_default_datareader_qos();
    dds::apply(topic.qos, qos);
    reader_ = participant.subscriber().create_datareader(&dds_topic, qos);
    if (reader_ == nullptr) throw DdsError(std::string("cannot create a reader for topic ") + topic.name);
    loop_ = std::make_unique<dds::ReaderLoop>(*reader_, [this] { drain(); });
  }
  ~IdentifiedReader() {
    loop_.reset();
    participant_.subscriber().delete_datareader(reader_);
  }
  IdentifiedReader(const IdentifiedReader&) = delete;
  IdentifiedReader& operator=(const IdentifiedReader&) = delete;

 private:
  void drain() {
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        GuidPrefixBytes writer{};
        const auto& prefix = info.sample_identity.writer_guid().guidPrefix.value;
        std::copy(std::begin(prefix), std::end(prefix), writer.begin());
        if (on_sample_) on_sample_(sample, writer);
      } else if (on_gone_) {
        T key;
        if (reader_->get_key_value(&key, info.instance_handle) == ReturnCode_t::RETCODE_OK) {
          on_gone_(key, info.instance_state == eprosima::fastdds::dds::NOT_ALIVE_DISPOSED_INSTANCE_STATE
                            ? dds::InstanceGone::kDisposed
                            : dds::InstanceGone::kNoWriters);
        }
      }
    }
  }

  dds::Participant& participant_;
  SampleCallback on_sample_;
  GoneCallback on_gone_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::unique_ptr<dds::ReaderLoop> loop_;
};

}  // namespace comuros::task_manager
