#include "comuros/dds/participant_events.h"

#include <sstream>

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>

#include <spdlog/spdlog.h>

namespace comuros::dds {

namespace {

std::string guid_text(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::ostringstream out;
  out << guid.guidPrefix;
  return out.str();
}

const char* discovery_word(eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS status) {
  using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
  switch (status) {
    case Info::DISCOVERED_PARTICIPANT: return "discovered";
    case Info::CHANGED_QOS_PARTICIPANT: return "changed its QoS:";
    case Info::REMOVED_PARTICIPANT: return "removed (it left)";
    case Info::DROPPED_PARTICIPANT: return "dropped (lease expired)";
  }
  return "unknown discovery event for";
}

}  // namespace

void ParticipantEvents::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                                 eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  spdlog::debug("dds participant {}: {} participant '{}' {}", local_name_, discovery_word(info.status),
                info.info.m_participantName.c_str(), guid_text(info.info.m_guid));
}

#if HAVE_SECURITY
void ParticipantEvents::onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                                    eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  using Info = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
  if (info.status == Info::AUTHORIZED_PARTICIPANT) {
    spdlog::debug("dds participant {}: authenticated participant {}", local_name_, guid_text(info.guid));
  } else {
    // Expected for outsiders; for one of our own processes it means a bad
    // identity, permissions or CA (check COMUROS_SECURITY_DIR on both hosts).
    spdlog::warn("dds participant {}: participant {} failed DDS-Security authentication or access control",
                 local_name_, guid_text(info.guid));
  }
}
#endif

}  // namespace comuros::dds
