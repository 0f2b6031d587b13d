// dds-probe --role pub|sub --text TEXT [--timeout S]
// One side of a two-process DDS exchange for the profile tests: the
// participant comes from the environment exactly as in every service
// (COMUROS_*, FASTRTPS_DEFAULT_PROFILES_FILE). It first prints one JSON line
// describing the participant Fast DDS actually created, so a test can tell
// which configuration won; then `pub` writes TEXT on comuros/chat and waits
// until a reader acknowledged it, `sub` waits for TEXT. Exit 0 on success,
// 1 on timeout, 2 on bad usage.
#include <cstdio>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <nlohmann/json.hpp>

#include "comuros/clock.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/service/args.h"
#include "comuros/service/service.h"

namespace {

using namespace comuros;
namespace rtps = eprosima::fastdds::rtps;

std::string discovery_name(eprosima::fastrtps::rtps::DiscoveryProtocol_t protocol) {
  using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
  switch (protocol) {
    case DiscoveryProtocol_t::SIMPLE: return "SIMPLE";
    case DiscoveryProtocol_t::CLIENT: return "CLIENT";
    case DiscoveryProtocol_t::SUPER_CLIENT: return "SUPER_CLIENT";
    case DiscoveryProtocol_t::SERVER: return "SERVER";
    case DiscoveryProtocol_t::BACKUP: return "BACKUP";
    default: return "OTHER";
  }
}

nlohmann::json describe(comuros::dds::Participant& participant) {
  const auto qos = participant.native().get_qos();
  nlohmann::json transports = nlohmann::json::array();
  nlohmann::json whitelist = nlohmann::json::array();
  for (const auto& descriptor : qos.transport().user_transports) {
    if (const auto* udp = dynamic_cast<const rtps::UDPv4TransportDescriptor*>(descriptor.get())) {
      transports.push_back("UDPv4");
      for (const std::string& address : udp->interfaceWhiteList) whitelist.push_back(address);
    } else if (dynamic_cast<const rtps::SharedMemTransportDescriptor*>(descriptor.get()) != nullptr) {
      transports.push_back("SHM");
    } else {
      transports.push_back("other");
    }
  }
  const auto& builtin = qos.wire_protocol().builtin;
  return {{"builtin_transports", qos.transport().use_builtin_transports},
          {"user_transports", transports},
          {"whitelist", whitelist},
          {"discovery", discovery_name(builtin.discovery_config.discoveryProtocol)},
          {"servers", builtin.discovery_config.m_DiscoveryServers.size()},
          {"initial_peers", builtin.initialPeersList.size()},
          {"metatraffic_unicast", builtin.metatrafficUnicastLocatorList.size()},
          {"metatraffic_multicast", builtin.metatrafficMulticastLocatorList.size()},
          {"lease_s", builtin.discovery_config.leaseDuration.seconds}};
}

int probe_main(int argc, char** argv) {
  auto args = service::Args::parse(argc, argv, {"role", "text", "timeout"});
  const std::string role = args ? args->get("role") : "";
  if (!args || (role != "pub" && role != "sub") || args->get("text").empty()) {
    std::fprintf(stderr, "usage: dds-probe --role pub|sub --text TEXT [--timeout S]\n");
    return 2;
  }
  const std::string text = args->get("text");
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(1000 * std::stod(args->get("timeout", "10"))));
  comuros::dds::Participant participant(comuros::dds::ParticipantOptions::from_env("dds-probe-" + role));
  std::printf("%s\n", describe(participant).dump().c_str());
  std::fflush(stdout);
  if (role == "pub") {
    comuros::dds::Writer<ChatMessage> writer(participant, topics::kChat);
    ChatMessage message;
    message.id("probe");
    message.role(CHAT_USER);
    message.source("dds-probe");
    message.text(text);
    message.stamp(wall_now_s());
    if (!writer.wait_for_readers(1, timeout)) {
      std::printf("no reader matched\n");
      return 1;
    }
    if (Status written = writer.write(message); !written) {
      std::printf("%s\n", written.error().message.c_str());
      return 1;
    }
    if (!writer.wait_for_acknowledgments(timeout)) {
      std::printf("not acknowledged\n");
      return 1;
    }
    std::printf("delivered\n");
    return 0;
  }
  std::atomic<bool> received{false};
  comuros::dds::Reader<ChatMessage> reader(participant, topics::kChat, [&](const ChatMessage& message) {
    if (message.text() == text) received = true;
  });
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!received && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::printf(received ? "received\n" : "nothing received\n");
  // Stay a moment so the writer sees its acknowledgment before we leave.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  return received ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) { return comuros::service::run_main("dds-probe", probe_main, argc, argv); }
