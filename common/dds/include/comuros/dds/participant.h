// One DDS participant per process, with the project's discovery settings,
// partition and network interface. RAII: everything created through it is
// deleted with it.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace eprosima::fastdds::dds {
class ContentFilteredTopic;
class DomainParticipant;
class Publisher;
class Subscriber;
class Topic;
class TypeSupport;
}  // namespace eprosima::fastdds::dds

namespace comuros::dds {

struct ParticipantOptions {
  int domain_id = 0;
  std::string partition;              // "" = default partition
  std::string name = "comuros";
  std::string interface_address;      // restrict UDP to this local IPv4 address ("" = all)
  std::vector<std::string> peers;     // unicast initial peers, for networks without multicast
  // Off by default: a peer killed mid-write can leave Fast DDS 2.9's shared
  // memory ports unusable for the others (docs/dds.md); UDP loopback is enough here.
  bool shared_memory = false;
  // Send and receive buffer of every UDP socket (COMUROS_UDP_BUFFER_BYTES).
  // The system's default (about 200 KB) overflows during the discovery and
  // DDS-Security handshake burst of a whole system starting on a loaded
  // machine (docs/security.md); Linux caps it at net.core.rmem_max/wmem_max.
  uint32_t udp_buffer_bytes = 4u << 20;
  // With DDS-Security, discovery is unicast only (docs/security.md): to this
  // host (COMUROS_INTERFACE or 127.0.0.1) and the peers, at the ports of
  // participant ids 0..peer_participants-1 (COMUROS_PEER_PARTICIPANTS): at
  // least the number of DDS processes on the busiest host.
  uint32_t peer_participants = 32;
  // How long peers wait before dropping this participant; also the
  // liveliness lease of state topics (qos.h). With a profiles file,
  // Participant replaces it by the profile's leaseDuration.
  std::chrono::milliseconds lease{2000};
  std::chrono::milliseconds announcement{500};
  // DDS-Security (docs/security.md): "" = off. When set, the participant
  // authenticates as <security_dir>/<identity>/ (made by
  // deploy/security/make-identities.sh) and Fast DDS's builtin PKI-DH,
  // Access-Permissions and AES-GCM-GMAC plugins are turned on.
  std::string security_dir;
  std::string identity;

  // Reads COMUROS_DOMAIN, COMUROS_PARTITION, COMUROS_INTERFACE, COMUROS_PEERS
  // (comma separated), COMUROS_SHM (1 enables shared memory), COMUROS_LEASE_MS,
  // COMUROS_UDP_BUFFER_BYTES, COMUROS_PEER_PARTICIPANTS.
  // Throws ConfigError on malformed values.
  static ParticipantOptions from_env(std::string process_name);
  // The identity a process uses when COMUROS_IDENTITY is not set, so one
  // COMUROS_SECURITY_DIR serves a whole system started by `comuros demo`:
  // robot-agent/R -> agent.R, driver-sim/R and driver-ros2/R -> driver.R,
  // comuros-* (the CLI) -> cli, anything else -> its own name.
  static std::string identity_for(const std::string& process_name);
};

// Fast DDS property name -> value that turns on the builtin security plugins
// for `options.identity` in `options.security_dir`. Throws ConfigError naming
// the missing file when the identity is incomplete.
std::map<std::string, std::string> security_properties(const ParticipantOptions& options);

class ParticipantEvents;
class FirstStringFilterFactory;

class Participant {
 public:
  explicit Participant(ParticipantOptions options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  const ParticipantOptions& options() const { return options_; }
  eprosima::fastdds::dds::DomainParticipant& native() { return *participant_; }
  eprosima::fastdds::dds::Publisher& publisher() { return *publisher_; }
  eprosima::fastdds::dds::Subscriber& subscriber() { return *subscriber_; }

  // Registers the type (once) and returns the topic (created once per name).
  eprosima::fastdds::dds::Topic& topic(const std::string& name, const eprosima::fastdds::dds::TypeSupport& type);
  // The samples of topic `name` whose first string is `value`
  // (first_string_filter.h), created once per (name, value).
  eprosima::fastdds::dds::ContentFilteredTopic& filtered_topic(const std::string& name,
                                                               const eprosima::fastdds::dds::TypeSupport& type,
                                                               const std::string& value);
  // How many times this process's participant evaluated a first-string filter:
  // for its writers (the matched readers' filters) and its own readers.
  std::uint64_t filter_evaluations() const;

 private:
  ParticipantOptions options_;
  std::unique_ptr<FirstStringFilterFactory> filters_;  // outlives participant_
  std::unique_ptr<ParticipantEvents> events_;  // outlives participant_ (deleted in the destructor)
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::map<std::pair<std::string, std::string>, eprosima::fastdds::dds::ContentFilteredTopic*> filtered_topics_;
};

}  // namespace comuros::dds
