#include "comuros/dds/participant.h"

#include "comuros/dds/participant_events.h"
#include "comuros/dds/first_string_filter.h"
#include "comuros/dds/thread_id_cache.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <regex>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <spdlog/spdlog.h>

#include "comuros/env.h"
#include "comuros/errors.h"

namespace comuros::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

namespace {

Duration_t to_duration(std::chrono::milliseconds ms) { return Duration_t(static_cast<long double>(ms.count()) / 1000.0L); }

// Fast DDS reads this variable itself; we read it too, to decide who owns the
// participant's transports and discovery (see Participant::Participant).
constexpr const char* kProfilesVariable = "FASTRTPS_DEFAULT_PROFILES_FILE";

// Loads the profiles file named by FASTRTPS_DEFAULT_PROFILES_FILE, failing
// loudly: Fast DDS only logs a bad file and carries on with its defaults,
// which would silently run a robot with the wrong transports.
bool load_profiles_file(fdds::DomainParticipantFactory& factory) {
  const std::string file = env::string(kProfilesVariable, "");
  if (file.empty()) {
    factory.load_profiles();
    return false;
  }
  if (factory.load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    throw ConfigError(std::string(kProfilesVariable) + "=" + file +
                      ": cannot load it as a Fast DDS XML profiles file (missing or malformed; the profiles in "
                      "deploy/dds/ are examples, docs/deployment.md explains them)");
  }
  factory.load_profiles();  // the same file again: Fast DDS remembers it and does not parse it twice
  return true;
}

// Fast DDS's own log (stdout) shows errors only; its warnings (and Info, in
// builds that keep it) with COMUROS_FASTDDS_LOG=error|warning|info, and
// COMUROS_FASTDDS_LOG_CATEGORY a regular expression of categories (e.g.
// SECURITY for the DDS-Security handshakes, docs/security.md). Once per process.
void configure_fastdds_log() {
  static std::once_flag once;
  std::call_once(once, [] {
    const std::string level = env::string("COMUROS_FASTDDS_LOG", "");
    if (level.empty()) return;
    using Log = fdds::Log;
    if (level == "error") {
      Log::SetVerbosity(Log::Kind::Error);
    } else if (level == "warning") {
      Log::SetVerbosity(Log::Kind::Warning);
    } else if (level == "info") {
      Log::SetVerbosity(Log::Kind::Info);
    } else {
      throw ConfigError("COMUROS_FASTDDS_LOG='" + level + "': use error, warning or info");
    }
    const std::string category = env::string("COMUROS_FASTDDS_LOG_CATEGORY", "");
    if (category.empty()) return;
    try {
      Log::SetCategoryFilter(std::regex(category));
    } catch (const std::regex_error& e) {
      throw ConfigError("COMUROS_FASTDDS_LOG_CATEGORY='" + category + "' is not a regular expression (" + e.what() + ")");
    }
  });
}

// Participant ids tried for free ports (see Participant::Participant).
constexpr uint32_t kPortTries = 1000;

// The project's own participant settings, used when no profiles file is given.
void apply_builtin_settings(const ParticipantOptions& options, fdds::DomainParticipantQos& qos) {
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = to_duration(options.lease);
  discovery.leaseDuration_announcementperiod = to_duration(options.announcement);
  // Announce quickly at start so peers on loopback match within milliseconds.
  discovery.initial_announcements.count = 5;
  discovery.initial_announcements.period = Duration_t(0, 50000000);

  // Our own UDP transport always (the builtin one is UDP + shared memory with
  // the system's default socket buffers).
  qos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  if (!options.interface_address.empty()) udp->interfaceWhiteList.push_back(options.interface_address);
  // The system default (212992 bytes here) overflowed when a secured system
  // of 14 processes started on a loaded machine: 20-180 datagrams dropped per
  // discovery socket, each one a resend and a delay (docs/security.md).
  // Linux caps the size at net.core.rmem_max / wmem_max.
  udp->receiveBufferSize = options.udp_buffer_bytes;
  udp->sendBufferSize = options.udp_buffer_bytes;
  qos.transport().user_transports.push_back(udp);
  if (options.shared_memory) {
    qos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  }
  if (!options.security_dir.empty()) {
    // DDS-Security: discovery over unicast only, so that every discovery
    // message and every PKI-DH handshake message of a peer reaches this
    // participant on one socket, read by one thread. Fast DDS 2.9 takes a
    // peer's authentication state out of its table while it handles a
    // discovery message from that peer (multicast: another receive thread)
    // and silently drops handshake messages arriving meanwhile; some of them
    // are never sent again, and the pair stayed unauthenticated for good
    // (docs/security.md, "Fixed: pairs of processes that never authenticated").
    const std::string local = options.interface_address.empty() ? "0.0.0.0" : options.interface_address;
    eprosima::fastrtps::rtps::Locator_t metatraffic;
    metatraffic.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(metatraffic, local);
    auto& builtin = qos.wire_protocol().builtin;
    builtin.metatrafficUnicastLocatorList.push_back(metatraffic);  // and no multicast one: multicast discovery off
    builtin.metatrafficMulticastLocatorList.clear();
    eprosima::fastrtps::rtps::Locator_t self;
    self.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(self, options.interface_address.empty() ? "127.0.0.1"
                                                                                        : options.interface_address);
    builtin.initialPeersList.push_back(self);  // the processes of this host
    // Announcements go to the discovery ports of participant ids 0..range-1 on every peer.
    udp->maxInitialPeersRange = options.peer_participants;
  }
  for (const std::string& peer : options.peers) {
    eprosima::fastrtps::rtps::Locator_t locator;
    if (!eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, peer)) {
      throw ConfigError("COMUROS_PEERS: '" + peer + "' is not an IPv4 address (example: 127.0.0.1,10.0.0.2)");
    }
    locator.kind = LOCATOR_KIND_UDPv4;
    qos.wire_protocol().builtin.initialPeersList.push_back(locator);
  }
}

void warn_ignored_when_profiled(const ParticipantOptions& options) {
  std::string ignored;
  if (!options.interface_address.empty()) ignored += " COMUROS_INTERFACE";
  if (!options.peers.empty()) ignored += " COMUROS_PEERS";
  if (options.shared_memory) ignored += " COMUROS_SHM";
  if (!ignored.empty()) {
    spdlog::warn("{} is set, so its profile decides transports and discovery; ignoring{}", kProfilesVariable, ignored);
  }
}

}  // namespace

ParticipantOptions ParticipantOptions::from_env(std::string process_name) {
  ParticipantOptions options;
  options.name = std::move(process_name);
  options.domain_id = static_cast<int>(env::integer("COMUROS_DOMAIN", 0, 0, 232));
  options.partition = env::string("COMUROS_PARTITION", "");
  options.interface_address = env::string("COMUROS_INTERFACE", "");
  options.peers = env::list("COMUROS_PEERS");
  options.shared_memory = env::integer("COMUROS_SHM", 0, 0, 1) == 1;
  options.lease = std::chrono::milliseconds(env::integer("COMUROS_LEASE_MS", 2000, 300, 600000));
  options.peer_participants = static_cast<uint32_t>(env::integer("COMUROS_PEER_PARTICIPANTS", options.peer_participants, 1, 120));
  options.udp_buffer_bytes = static_cast<uint32_t>(
      env::integer("COMUROS_UDP_BUFFER_BYTES", options.udp_buffer_bytes, 65536, 268435456));
  options.announcement = std::max(std::chrono::milliseconds(100), options.lease / 4);
  options.security_dir = env::string("COMUROS_SECURITY_DIR", "");
  options.identity = env::string("COMUROS_IDENTITY", identity_for(options.name));
  return options;
}

std::string ParticipantOptions::identity_for(const std::string& process_name) {
  const auto slash = process_name.find('/');
  if (slash != std::string::npos) {
    const std::string role = process_name.substr(0, slash);
    const std::string robot = process_name.substr(slash + 1);
    if (role == "robot-agent") return "agent." + robot;
    if (role == "driver-sim" || role == "driver-ros2") return "driver." + robot;
  }
  if (process_name.rfind("comuros-", 0) == 0) return "cli";
  return process_name;
}

std::map<std::string, std::string> security_properties(const ParticipantOptions& options) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(options.security_dir) / options.identity;
  const auto file = [&](const char* name) {
    const fs::path path = dir / name;
    if (!fs::is_regular_file(path)) {
      throw ConfigError("COMUROS_SECURITY_DIR: identity '" + options.identity + "' has no " + path.string() +
                        " (make it with deploy/security/make-identities.sh " + options.security_dir +
                        ", or set COMUROS_IDENTITY to one of the directories there)");
    }
    return "file://" + fs::absolute(path).string();
  };
  if (options.identity.empty()) throw ConfigError("COMUROS_IDENTITY is empty while COMUROS_SECURITY_DIR is set");
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return {{"dds.sec.auth.plugin", "builtin.PKI-DH"},
          {auth + "identity_ca", file("identity_ca.cert.pem")},
          {auth + "identity_certificate", file("cert.pem")},
          {auth + "private_key", file("key.pem")},
          {"dds.sec.access.plugin", "builtin.Access-Permissions"},
          {access + "permissions_ca", file("permissions_ca.cert.pem")},
          {access + "governance", file("governance.p7s")},
          {access + "permissions", file("permissions.p7s")},
          {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}};
}

Participant::Participant(ParticipantOptions options) : options_(std::move(options)) {
  configure_fastdds_log();
  if (!thread_ids_cached()) spdlog::warn("dds: libc's syscall() was not found; thread ids are not cached (thread_id_cache.h)");
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Profiles apply only when loaded before the default QoS is read.
  const bool profiled = load_profiles_file(*factory);
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(options_.name);
  // Precedence: a profiles file owns the whole participant (transports,
  // interfaces, peers, discovery protocol and timing), because the cases it is
  // for (containers, one interface, unicast peers, a discovery server) are
  // exactly the ones where our defaults are wrong; mixing the two would make
  // the effective configuration impossible to read from either. Without a
  // file, the COMUROS_* settings apply (apply_builtin_settings). Domain and partition always
  // come from the options.
  if (profiled) {
    warn_ignored_when_profiled(options_);
    // The profile's lease is the one peers use to drop this participant: the
    // liveliness of state topics follows it too (qos.h).
    const Duration_t profile_lease = qos.wire_protocol().builtin.discovery_config.leaseDuration;
    if (profile_lease != eprosima::fastrtps::c_TimeInfinite) {
      options_.lease = std::chrono::milliseconds(
          static_cast<int64_t>(profile_lease.seconds) * 1000 + profile_lease.nanosec / 1000000);
    }
  } else {
    apply_builtin_settings(options_, qos);
  }
  // Each participant of a host takes the ports of the first participant id
  // whose ports are free, trying one id after another; Fast DDS gives up
  // after 100 (`mutation_tries`), and a host's 101st participant in a domain
  // then had no unicast locator of its own: nobody ever discovered it (the
  // last drivers of `comuros bench scale --robots 50`, 105 participants).
  // Enough for the 205 of a 100-robot team on one host, with or without a
  // profiles file; the ports go past the domain's 250 (into the next
  // domains' ranges, which a participant of those domains would then skip).
  qos.wire_protocol().builtin.mutation_tries = std::max(qos.wire_protocol().builtin.mutation_tries, kPortTries);
  // Security is independent of who owns transports and discovery: it applies
  // with or without a profiles file.
  if (!options_.security_dir.empty()) {
    for (const auto& [name, value] : security_properties(options_)) {
      qos.properties().properties().emplace_back(name, value);
    }
  }
  // Discovery and authentication callbacks only (they are not status-masked);
  // every entity status stays with the entities' own listeners and conditions.
  events_ = std::make_unique<ParticipantEvents>(options_.name);
  participant_ = factory->create_participant(options_.domain_id, qos, events_.get(), fdds::StatusMask::none());
  if (participant_ == nullptr) {
    // With security on, Fast DDS logs the plugin's reason (bad signature,
    // expired certificate, subject not in the permissions) before this.
    throw DdsError("cannot create a DDS participant on domain " + std::to_string(options_.domain_id) +
                   (options_.security_dir.empty() ? std::string()
                                                  : " with identity '" + options_.identity + "' from " +
                                                        options_.security_dir + " (see the Fast DDS security error above)"));
  }
  spdlog::debug("dds participant {}: {} on domain {}{}", options_.name,
                [&] {
                  std::ostringstream guid;
                  guid << participant_->guid().guidPrefix;
                  return guid.str();
                }(),
                options_.domain_id, options_.security_dir.empty() ? "" : " as identity " + options_.identity);
  // Before any writer exists: a writer filters for a matched reader only
  // when it knows the reader's filter class (first_string_filter.h).
  filters_ = std::make_unique<FirstStringFilterFactory>();
  if (participant_->register_content_filter_factory(kFirstStringFilterClass, filters_.get()) != ReturnCode_t::RETCODE_OK) {
    factory->delete_participant(participant_);
    throw DdsError(std::string("cannot register the DDS content filter class ") + kFirstStringFilterClass);
  }
  fdds::PublisherQos pub_qos = participant_->get_default_publisher_qos();
  fdds::SubscriberQos sub_qos = participant_->get_default_subscriber_qos();
  if (!options_.partition.empty()) {
    pub_qos.partition().push_back(options_.partition.c_str());
    sub_qos.partition().push_back(options_.partition.c_str());
  }
  publisher_ = participant_->create_publisher(pub_qos);
  subscriber_ = participant_->create_subscriber(sub_qos);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    throw DdsError("cannot create the DDS publisher/subscriber (partition '" + options_.partition + "')");
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  participant_->set_listener(nullptr);
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic& Participant::topic(const std::string& name, const fdds::TypeSupport& type) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  auto found = topics_.find(name);
  if (found != topics_.end()) return *found->second;
  fdds::TypeSupport support = type;
  if (participant_->find_type(support.get_type_name()) == nullptr &&
      support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register DDS type " + support.get_type_name());
  }
  fdds::Topic* topic = participant_->create_topic(name, support.get_type_name(), participant_->get_default_topic_qos());
  if (topic == nullptr) throw DdsError("cannot create DDS topic " + name);
  topics_.emplace(name, topic);
  return *topic;
}

fdds::ContentFilteredTopic& Participant::filtered_topic(const std::string& name, const fdds::TypeSupport& type,
                                                       const std::string& value) {
  fdds::Topic& related = topic(name, type);
  std::lock_guard<std::mutex> lock(topics_mutex_);
  const auto key = std::make_pair(name, value);
  if (auto found = filtered_topics_.find(key); found != filtered_topics_.end()) return *found->second;
  // The name is local to this participant; readers announce the related
  // topic's name, the expression and the parameter.
  const std::string local_name = name + "|" + std::to_string(filtered_topics_.size());
  fdds::ContentFilteredTopic* filtered = participant_->create_contentfilteredtopic(
      local_name, &related, "first_string = %0", {value}, kFirstStringFilterClass);
  if (filtered == nullptr) throw DdsError("cannot create a content-filtered topic of " + name + " for '" + value + "'");
  filtered_topics_.emplace(key, filtered);
  return *filtered;
}

std::uint64_t Participant::filter_evaluations() const { return filters_->evaluations(); }

}  // namespace comuros::dds
