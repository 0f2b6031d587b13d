// The DomainParticipantListener behind every Participant: it only logs which
// remote participants were discovered, lost and (with DDS-Security)
// authenticated or refused. Fast DDS says none of this by itself, and a pair
// of processes that never match is otherwise invisible (docs/security.md):
// COMUROS_LOG_LEVEL=debug shows every step, a refused participant is a warning.
#pragma once

#include <string>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

namespace comuros::dds {

class ParticipantEvents : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit ParticipantEvents(std::string local_name) : local_name_(std::move(local_name)) {}

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
#if HAVE_SECURITY
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant* participant,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
#endif

 private:
  std::string local_name_;
};

}  // namespace comuros::dds
