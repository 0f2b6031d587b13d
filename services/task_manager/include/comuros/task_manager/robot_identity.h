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
#include <map>
#include <string>
#include <vector>

#include "comuros/dds/reader.h"
#include "comuros/errors.h"

namespace comuros::task_manager {

using GuidPrefixBytes = dds::WriterPrefix;  // dds::Reader hands it to identified callbacks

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

}  // namespace comuros::task_manager
