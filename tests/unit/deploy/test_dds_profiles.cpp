// Each Fast DDS profile in deploy/dds/ loads, wins over the code's own
// transport settings, and carries a sample between two separate processes.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "comuros/ids.h"
#include "comuros/process/process_group.h"
#include "comuros/testing/isolation.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// A UDP port nobody uses right now (the kernel picks it).
int free_udp_port() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  socklen_t length = sizeof(address);
  if (bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    close(fd);
    return -1;
  }
  close(fd);
  return ntohs(address.sin_port);
}

struct Exchange {
  int pub_status = -1;
  int sub_status = -1;
  nlohmann::json pub_participant;  // what the publisher's participant was made of
  std::string pub_log;
  std::string sub_log;
};

class DdsProfiles : public ::testing::Test {
 protected:
  void SetUp() override {
    isolation_ = testing::make_isolation();
    work_ = fs::temp_directory_path() / ("comuros-dds-profiles-" + unique_id("t"));
    fs::create_directories(work_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(work_, ignored);
  }

  static fs::path profile(const std::string& name) { return fs::path(COMUROS_SOURCE_DIR) / "deploy" / "dds" / name; }

  // Runs a subscriber and a publisher process, both configured by `profile_file`.
  Exchange exchange(const fs::path& profile_file, std::chrono::seconds timeout,
                    std::map<std::string, std::string> extra_env = {}) {
    process::ProcessGroup group(work_ / unique_id("logs"));
    std::map<std::string, std::string> env{{"COMUROS_DOMAIN", std::to_string(isolation_.domain_id)},
                                           {"COMUROS_PARTITION", isolation_.partition},
                                           {"FASTRTPS_DEFAULT_PROFILES_FILE", profile_file.string()}};
    env.insert(extra_env.begin(), extra_env.end());
    const std::string text = unique_id("sample");
    const std::string seconds = std::to_string(timeout.count());
    auto sub = group.start({"sub", COMUROS_PROBE, {"--role", "sub", "--text", text, "--timeout", seconds}, env});
    auto pub = group.start({"pub", COMUROS_PROBE, {"--role", "pub", "--text", text, "--timeout", seconds}, env});
    Exchange result;
    if (!sub || !pub) return result;
    testing::eventually([&] {
      for (const auto& [name, status] : group.reap()) {
        const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        (name == "pub" ? result.pub_status : result.sub_status) = code;
      }
      return result.pub_status != -1 && result.sub_status != -1;
    }, timeout + 10s);
    group.stop();
    result.pub_log = read(pub->log);
    result.sub_log = read(sub->log);
    // The probe's description is its first JSON line (warnings may come before it).
    std::istringstream lines(result.pub_log);
    for (std::string line; std::getline(lines, line);) {
      if (!line.empty() && line.front() == '{') {
        result.pub_participant = nlohmann::json::parse(line, nullptr, false);
        break;
      }
    }
    return result;
  }

  testing::Isolation isolation_;
  fs::path work_;
};

#define EXPECT_DELIVERED(result)                                             \
  EXPECT_EQ((result).sub_status, 0) << "sub: " << (result).sub_log;          \
  EXPECT_EQ((result).pub_status, 0) << "pub: " << (result).pub_log;          \
  EXPECT_NE((result).sub_log.find("received"), std::string::npos) << (result).sub_log

TEST_F(DdsProfiles, DefaultKeepsSharedMemoryAndUdpAlthoughTheCodeDefaultsToUdpOnly) {
  const auto result = exchange(profile("default.xml"), 15s);
  EXPECT_DELIVERED(result);
  // The code alone would have switched the built-in transports off (COMUROS_SHM unset).
  EXPECT_EQ(result.pub_participant["builtin_transports"], true) << result.pub_log;
  EXPECT_TRUE(result.pub_participant["user_transports"].empty()) << result.pub_log;
  EXPECT_EQ(result.pub_participant["lease_s"], 2) << result.pub_log;
}

TEST_F(DdsProfiles, UdpOnly) {
  const auto result = exchange(profile("udp.xml"), 15s);
  EXPECT_DELIVERED(result);
  EXPECT_EQ(result.pub_participant["builtin_transports"], false) << result.pub_log;
  EXPECT_EQ(result.pub_participant["user_transports"], nlohmann::json::array({"UDPv4"})) << result.pub_log;
  EXPECT_TRUE(result.pub_participant["whitelist"].empty()) << result.pub_log;
}

TEST_F(DdsProfiles, ExplicitInterfaceAndTheProfileWinsOverComurosInterface) {
  // COMUROS_INTERFACE names an address this machine does not have: if the code
  // applied it, nothing could be exchanged.
  const auto result = exchange(profile("interface.xml"), 15s, {{"COMUROS_INTERFACE", "192.0.2.77"}});
  EXPECT_DELIVERED(result);
  EXPECT_EQ(result.pub_participant["whitelist"], nlohmann::json::array({"127.0.0.1"})) << result.pub_log;
  EXPECT_NE(result.pub_log.find("ignoring COMUROS_INTERFACE"), std::string::npos) << result.pub_log;
}

TEST_F(DdsProfiles, UnicastPeersWithoutMulticast) {
  const auto result = exchange(profile("unicast.xml"), 15s);
  EXPECT_DELIVERED(result);
  EXPECT_EQ(result.pub_participant["initial_peers"], 1) << result.pub_log;
  EXPECT_EQ(result.pub_participant["metatraffic_unicast"], 1) << result.pub_log;
  EXPECT_EQ(result.pub_participant["metatraffic_multicast"], 0) << result.pub_log;
}

TEST_F(DdsProfiles, UnicastDiscoveryReallyGoesOnlyToThePeers) {
  // The same profile with a peer that is not this machine (TEST-NET-1): were
  // multicast discovery still on, the two processes would find each other anyway.
  std::string xml = read(profile("unicast.xml"));
  const std::string peer = "<initialPeersList>\n            <locator>\n              <udpv4><address>127.0.0.1</address>";
  const size_t at = xml.find(peer);
  ASSERT_NE(at, std::string::npos) << "unicast.xml changed shape; update this test";
  xml.replace(at, peer.size(), "<initialPeersList>\n            <locator>\n              <udpv4><address>192.0.2.1</address>");
  const fs::path elsewhere = work_ / "unicast-elsewhere.xml";
  std::ofstream(elsewhere) << xml;
  const auto result = exchange(elsewhere, 4s);
  EXPECT_EQ(result.sub_status, 1) << result.sub_log;
  EXPECT_EQ(result.pub_status, 1) << result.pub_log;
}

class DiscoveryServer : public DdsProfiles {
 protected:
  // A copy of deploy/dds/discovery-server.xml pointing at `port`.
  fs::path profile_for_port(int port) {
    std::string xml = read(profile("discovery-server.xml"));
    const std::string default_port = "<port>11811</port>";
    const size_t at = xml.find(default_port);
    EXPECT_NE(at, std::string::npos) << "discovery-server.xml no longer uses port 11811; update this test";
    if (at != std::string::npos) xml.replace(at, default_port.size(), "<port>" + std::to_string(port) + "</port>");
    const fs::path file = work_ / "discovery-server.xml";
    std::ofstream(file) << xml;
    return file;
  }
};

TEST_F(DiscoveryServer, ClientsExchangeThroughTheServer) {
  const int port = free_udp_port();
  ASSERT_GT(port, 0);
  process::ProcessGroup server(work_ / "server");
  auto started = server.start({"fast-discovery-server", "/usr/bin/fast-discovery-server",
                               {"-i", "0", "-l", "127.0.0.1", "-p", std::to_string(port)}, {}});
  ASSERT_TRUE(started) << started.error().message << " (package fastdds-tools; bash deploy/setup.sh installs it)";
  // The server prints its GUID prefix once it listens.
  ASSERT_TRUE(testing::eventually([&] { return read(started->log).find("Server is running") != std::string::npos; }, 10s))
      << read(started->log);
  const auto result = exchange(profile_for_port(port), 15s);
  EXPECT_DELIVERED(result);
  EXPECT_EQ(result.pub_participant["discovery"], "CLIENT") << result.pub_log;
  EXPECT_EQ(result.pub_participant["servers"], 1) << result.pub_log;
}

TEST_F(DiscoveryServer, WithoutTheServerClientsFindNobody) {
  const auto result = exchange(profile_for_port(free_udp_port()), 4s);
  EXPECT_EQ(result.sub_status, 1) << result.sub_log;
  EXPECT_EQ(result.pub_status, 1) << result.pub_log;
}

TEST_F(DdsProfiles, AMissingProfileFileIsAClearError) {
  const auto result = exchange(work_ / "nowhere.xml", 3s);
  EXPECT_EQ(result.pub_status, 1);
  EXPECT_NE(result.pub_log.find("FASTRTPS_DEFAULT_PROFILES_FILE=" + (work_ / "nowhere.xml").string()), std::string::npos)
      << result.pub_log;
}

}  // namespace
}  // namespace comuros
