#include "comuros/task_manager/robot_identity.h"

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <cstdio>

namespace comuros::task_manager {

std::array<uint8_t, 6> RobotIdentities::prefix_of_certificate(const std::filesystem::path& cert_pem) {
  std::FILE* file = std::fopen(cert_pem.c_str(), "r");
  if (file == nullptr) {
    throw ConfigError(cert_pem.string() + ": cannot open (make the identities with deploy/security/make-identities.sh)");
  }
  X509* cert = PEM_read_X509(file, nullptr, nullptr, nullptr);
  std::fclose(file);
  if (cert == nullptr) throw ConfigError(cert_pem.string() + ": not a PEM certificate");
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  const bool ok = X509_NAME_digest(X509_get_subject_name(cert), EVP_sha256(), md, &length) == 1 && length == 32;
  X509_free(cert);
  if (!ok) throw ConfigError(cert_pem.string() + ": cannot hash the subject name");
  // The same bit layout as Fast DDS's PKIDH adjust_participant_key (DDS-Security
  // 1.1, 9.3.3): a set top bit, then the first 47 bits of the digest.
  std::array<uint8_t, 6> prefix{};
  prefix[0] = static_cast<uint8_t>(0x80 | (md[0] >> 1));
  for (size_t i = 1; i < prefix.size(); ++i) prefix[i] = static_cast<uint8_t>((md[i - 1] << 7) | (md[i] >> 1));
  return prefix;
}

RobotIdentities RobotIdentities::load(const std::filesystem::path& security_dir, const std::vector<std::string>& robots) {
  RobotIdentities identities;
  identities.enabled_ = true;
  for (const std::string& robot : robots) {
    identities.prefixes_[robot] = prefix_of_certificate(security_dir / ("agent." + robot) / "cert.pem");
  }
  return identities;
}

bool RobotIdentities::may_speak_for(const GuidPrefixBytes& writer, const std::string& robot) const {
  if (!enabled_) return true;
  const auto found = prefixes_.find(robot);
  if (found == prefixes_.end()) return false;  // not a robot of this scenario: nobody speaks for it
  return std::equal(found->second.begin(), found->second.end(), writer.begin());
}

}  // namespace comuros::task_manager
