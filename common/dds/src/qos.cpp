#include "comuros/dds/qos.h"

#include <string>

#include <algorithm>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "comuros/errors.h"

namespace comuros::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

namespace {

Duration_t to_duration(std::chrono::milliseconds ms) { return Duration_t(static_cast<long double>(ms.count()) / 1000.0L); }

// Fast DDS 2.9: max_instances defaults to 10 (writes fail beyond it) and
// unlimited (-1) makes writes fail too; finite, consistent limits it is.
// Keyed topics also need max_samples >= max_instances * depth.
constexpr int32_t kMaxInstances = 2000;

template <typename Qos>
void apply_common(const QosOptions& options, Qos& qos, std::chrono::milliseconds lease) {
  const bool reliable = options.profile != Profile::kStream;
  qos.reliability().kind = reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  const bool transient = options.profile == Profile::kState || options.profile == Profile::kHistory;
  qos.durability().kind = transient ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  const int32_t depth = std::max<int32_t>(1, options.depth);
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  qos.resource_limits().max_instances = kMaxInstances;
  qos.resource_limits().max_samples_per_instance = depth;
  qos.resource_limits().max_samples = kMaxInstances * depth;
  qos.resource_limits().allocated_samples = std::min(depth, 64);
  if (options.liveliness && lease.count() > 0) {
    qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = to_duration(lease);
    qos.liveliness().announcement_period = to_duration(lease / 4);
  }
}

// Payloads sized to what is really sent, reused: the default preallocates
// every history slot at the type's maximum size, and for the project's
// unbounded strings and sequences that maximum is large (memory per process).
template <typename Qos>
void apply_memory_policy(Qos& qos) {
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
}

}  // namespace

void apply(const QosOptions& options, fdds::DataWriterQos& qos, std::chrono::milliseconds lease) {
  apply_common(options, qos, lease);
  // The 3 s default heartbeat makes a lost sample or a late joiner wait seconds.
  qos.reliable_writer_qos().times.heartbeatPeriod = Duration_t(0, 100000000);
  qos.reliable_writer_qos().times.nackResponseDelay = Duration_t(0, 5000000);
  qos.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  // Offered by every writer; readers request none (always compatible) unless they ask (request_deadline).
  if (options.deadline.count() > 0) qos.deadline().period = to_duration(options.deadline);
  // Readers with a first-string filter (first_string_filter.h) get only their
  // samples, decided here; beyond this many such readers the rest filter the
  // samples themselves. Fast DDS's default, 32, is less than a team.
  qos.writer_resource_limits().reader_filters_allocation = eprosima::fastrtps::ResourceLimitedContainerConfig(0, 1024, 1);
  apply_memory_policy(qos);
}

void apply(const QosOptions& options, fdds::DataReaderQos& qos, std::chrono::milliseconds lease) {
  apply_common(options, qos, lease);
  qos.reliable_reader_qos().times.heartbeatResponseDelay = Duration_t(0, 5000000);
  apply_memory_policy(qos);
}

void request_deadline(const char* topic, const QosOptions& options, std::chrono::milliseconds requested,
                      fdds::DataReaderQos& qos) {
  if (options.deadline.count() <= 0) {
    throw DdsError(std::string("topic ") + topic +
                   " has no deadline, so its writers offer none and a reader asking for one would match no writer; "
                   "give the topic a deadline in topics.h (QosOptions::with_deadline) or read it without one");
  }
  const std::chrono::milliseconds period = requested.count() > 0 ? requested : options.deadline;
  if (period < options.deadline) {
    throw DdsError(std::string("a reader of ") + topic + " asks for a deadline of " + std::to_string(period.count()) +
                   " ms, shorter than the " + std::to_string(options.deadline.count()) +
                   " ms its writers offer: it would match no writer; ask for at least " +
                   std::to_string(options.deadline.count()) + " ms");
  }
  qos.deadline().period = to_duration(period);
}

}  // namespace comuros::dds
