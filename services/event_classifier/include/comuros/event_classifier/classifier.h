// The event classifier service: raw events in; a relevant/irrelevant decision
// with its reason out (chat and comuros/event/classified). Decisions come from
// the gateway's classifier route, given the active goals, robots and world.
#pragma once

#include <chrono>
#include <condition_variable>

#include <memory>
#include <mutex>

#include <nlohmann/json.hpp>

#include "comuros/dds/reader.h"
#include "comuros/dds/request_reply.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/event_classifier/burst_filter.h"
#include "comuros/scenario/scenario.h"
#include "comuros/work_queue.h"

namespace comuros::event_classifier {

struct Decision {
  bool relevant = false;
  std::string reason;
};

// Reads the model's reply {"relevant": bool, "reason": string}.
Expected<Decision> read_decision(const std::string& content);
const nlohmann::json& decision_schema();
nlohmann::json classifier_messages(const nlohmann::json& context);

// A raw event from any participant before it is classified: id and source up
// to 256 bytes, text up to 4000 (the chat's limit), all valid UTF-8, at most
// 64 observations with finite positions. Failing events are dropped with a
// logged warning (never classified, never put in the chat).
struct RawEventLimits {
  std::size_t max_text_bytes = 4000;
  std::size_t max_name_bytes = 256;
  std::size_t max_observations = 64;
};
Status check_raw_event(const RawEvent& event, const RawEventLimits& limits = {});

// The chat message that shows an event's classification has an id made from
// the event (not a counter): a restarted classifier re-classifies the events
// still in their writers' history, and every chat reader (task manager, chat
// views, observers) drops a message id it already holds, so the user sees
// each event's classification once.
std::string event_chat_id(const RawEvent& event);

class EventClassifier {
 public:
  // A freshly (re)started classifier may get the raw events it missed from
  // their writers' history before it has the task manager's plan: it waits
  // at most `plan_wait` for a first plan, so they are judged against the
  // active goals and not against an empty mission.
  EventClassifier(dds::Participant& participant, const scenario::Scenario& scenario,
                  BurstFilterOptions filter_options = {},
                  std::chrono::milliseconds plan_wait = std::chrono::milliseconds(3000));

 private:
  void on_raw(const RawEvent& event);
  void classify(const RawEvent& event);
  nlohmann::json context(const RawEvent& event);

  const scenario::Scenario& scenario_;
  std::mutex mutex_;
  BurstFilter filter_;
  Plan latest_plan_;
  bool have_plan_ = false;
  std::condition_variable plan_arrived_;
  std::chrono::steady_clock::time_point plan_wait_until_;

  dds::Writer<ClassifiedEvent> classified_writer_;
  dds::Writer<ChatMessage> chat_writer_;
  dds::Requester<LlmRequest, LlmReply> llm_;
  WorkQueue worker_{1};  // one at a time, in order of arrival
  dds::Reader<Plan> plan_reader_;
  dds::Reader<RawEvent> raw_reader_;
};

}  // namespace comuros::event_classifier
