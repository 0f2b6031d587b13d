#include "bench_discovery_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace comuros::cli {
namespace {

namespace fs = std::filesystem;

// The GUID prefix fast-discovery-server uses for server id 0 (-i 0).
constexpr const char* kServerPrefix = "44.53.00.5f.45.50.52.4f.53.49.4d.41";

Expected<fs::path> find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir) / program;
    if (!dir.empty() && access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return make_error(ErrorCode::kNotFound, program + " is not on PATH: install package fastdds-tools (deploy/setup.sh does)");
}

// A UDP port nobody uses right now on 127.0.0.1 (the kernel's choice).
Expected<int> free_udp_port() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return make_error(ErrorCode::kUnavailable, "cannot open a UDP socket to find a free port");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  const bool ok = bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
                  getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0;
  close(fd);
  if (!ok) return make_error(ErrorCode::kUnavailable, "cannot bind a UDP socket on 127.0.0.1 to find a free port");
  return static_cast<int>(ntohs(address.sin_port));
}

std::string duration_xml(std::chrono::milliseconds value) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(value).count();
  return "<sec>" + std::to_string(ns / 1000000000) + "</sec><nanosec>" + std::to_string(ns % 1000000000) + "</nanosec>";
}

// A profiles document: one UDPv4 transport with 4 MB socket buffers
// (net.core.rmem_max here), as the project's own participants have (with the
// system's 208 KB the server's one socket dropped about 2000 datagrams while a
// 50-robot team, 105 clients, started), and the default participant on it
// with `builtin` (the discovery settings).
std::string profiles_xml(const std::string& participant, const std::string& builtin) {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>comuros_udp_ds</transport_id><type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize><receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name=")" + participant + R"(" is_default_profile="true">
      <rtps>
        <builtin>)" + builtin + R"(</builtin>
        <userTransports><transport_id>comuros_udp_ds</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
)";
}

// The server's own profile (its id, address and port come from the command
// line, which overrides the file).
std::string server_profile() {
  return profiles_xml("comuros_discovery_server", "<discovery_config><discoveryProtocol>SERVER</discoveryProtocol></discovery_config>");
}

// The same client profile as deploy/dds/discovery-server.xml, for this server.
std::string client_profile(int port, std::chrono::milliseconds lease) {
  return profiles_xml("comuros_discovery_client", R"(
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix=")" + std::string(kServerPrefix) + R"(">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>127.0.0.1</address><port>)" + std::to_string(port) + R"(</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <clientAnnouncementPeriod><sec>0</sec><nanosec>250000000</nanosec></clientAnnouncementPeriod>
            <leaseDuration>)" + duration_xml(lease) + R"(</leaseDuration>
            <leaseAnnouncement>)" + duration_xml(lease / 4) + R"(</leaseAnnouncement>
          </discovery_config>
        )");
}

}  // namespace

std::map<std::string, std::string> DiscoveryServer::env() const {
  return {{"FASTRTPS_DEFAULT_PROFILES_FILE", profile.string()}};
}

Expected<DiscoveryServer> start_discovery_server(process::ProcessGroup& group, std::chrono::milliseconds lease) {
  auto program = find_on_path("fast-discovery-server");
  if (!program) return program.error();
  auto port = free_udp_port();
  if (!port) return port.error();
  DiscoveryServer server;
  server.port = *port;
  server.profile = group.log_dir() / "discovery-client.xml";
  std::error_code ignored;
  fs::create_directories(group.log_dir(), ignored);
  {
    std::ofstream out(server.profile);
    out << client_profile(server.port, lease);
    if (!out) return make_error(ErrorCode::kUnavailable, server.profile.string() + ": cannot write the discovery client profile");
  }
  const fs::path server_file = group.log_dir() / "discovery-server.xml";
  {
    std::ofstream out(server_file);
    out << server_profile();
    if (!out) return make_error(ErrorCode::kUnavailable, server_file.string() + ": cannot write the discovery server profile");
  }
  process::ChildSpec spec{"discovery-server", *program,
                          {"-x", server_file.string(), "-i", "0", "-l", "127.0.0.1", "-p", std::to_string(server.port)}, {}};
  if (auto started = group.start(spec); !started) return started.error();
  return server;
}

}  // namespace comuros::cli
