// `comuros bench scale --discovery-server`: a Fast DDS Discovery Server
// (fast-discovery-server, package fastdds-tools) for the benchmark's system,
// and the client profile that makes every participant of the run use it.
#pragma once

#include <chrono>
#include <filesystem>
#include <map>
#include <string>

#include "comuros/expected.h"
#include "comuros/process/process_group.h"

namespace comuros::cli {

struct DiscoveryServer {
  int port = 0;
  std::filesystem::path profile;  // client profile (FASTRTPS_DEFAULT_PROFILES_FILE)
  // What the children and this process need in their environment.
  std::map<std::string, std::string> env() const;
};

// Starts the server on 127.0.0.1 (a free UDP port) as a child of `group` and
// writes the client profile into the group's log folder. `lease` is the
// participants' lease (announcements every quarter of it).
Expected<DiscoveryServer> start_discovery_server(process::ProcessGroup& group, std::chrono::milliseconds lease);

}  // namespace comuros::cli
