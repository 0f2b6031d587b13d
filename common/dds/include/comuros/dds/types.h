// The generated topic types (fastddsgen, from idl/) and their type supports.
#pragma once

#include <comuros_idl/ChatPubSubTypes.h>
#include <comuros_idl/CommonPubSubTypes.h>
#include <comuros_idl/DriverPubSubTypes.h>
#include <comuros_idl/EventPubSubTypes.h>
#include <comuros_idl/LlmPubSubTypes.h>
#include <comuros_idl/RobotPubSubTypes.h>
#include <comuros_idl/TaskPubSubTypes.h>
#include <comuros_idl/WorldPubSubTypes.h>

#include "comuros/dds/topic.h"

#define COMUROS_DDS_TYPE(NAME)                           \
  template <>                                            \
  struct comuros::dds::TypeSupportFor<comuros::NAME> {   \
    using type = comuros::NAME##PubSubType;              \
  };

COMUROS_DDS_TYPE(ChatMessage)
COMUROS_DDS_TYPE(UserCommand)
COMUROS_DDS_TYPE(ChatHistoryRequest)
COMUROS_DDS_TYPE(ChatHistoryReply)
COMUROS_DDS_TYPE(Plan)
COMUROS_DDS_TYPE(TaskAssignment)
COMUROS_DDS_TYPE(TaskStatus)
COMUROS_DDS_TYPE(RobotState)
COMUROS_DDS_TYPE(ServiceStatus)
COMUROS_DDS_TYPE(RawEvent)
COMUROS_DDS_TYPE(ClassifiedEvent)
COMUROS_DDS_TYPE(LlmRequest)
COMUROS_DDS_TYPE(LlmReply)
COMUROS_DDS_TYPE(DriverGoal)
COMUROS_DDS_TYPE(DriverFeedback)
COMUROS_DDS_TYPE(DriverResult)
COMUROS_DDS_TYPE(DriverCancel)
COMUROS_DDS_TYPE(DriverState)
COMUROS_DDS_TYPE(FormationState)
COMUROS_DDS_TYPE(WorldState)
COMUROS_DDS_TYPE(WorldCommand)
COMUROS_DDS_TYPE(WorldReply)

#undef COMUROS_DDS_TYPE
