// A content filter "the sample's first string equals the parameter", which
// Fast DDS evaluates in the writer's process: a sample is sent only to the
// readers it is for. Why: every agent read every TaskAssignment and every
// LlmReply, and every driver every WorldReply, to drop all but its own: O(N^2)
// deliveries in a team of N (docs/performance.md).
//
// Every topic type starts with a string (its key, its id) or with a
// RequestHeader, whose first member is client_id: so "first string" is the
// robot of a TaskAssignment and the client of a reply. test_first_string_filter
// checks it for each type. The filter reads the serialized sample (CDR or
// XCDR2: a 4-byte encapsulation header, then the string's uint32 length, then
// its characters and a NUL), so it needs no type object and costs one comparison.
#pragma once

#include <atomic>
#include <cstdint>
#include <string_view>

#include <fastdds/dds/topic/IContentFilterFactory.hpp>

namespace comuros::dds {

// The filter class name, as readers announce it in discovery.
inline constexpr const char* kFirstStringFilterClass = "COMUROS_FIRST_STRING";

// Whether the first string of a serialized sample (encapsulation included)
// equals `value`. False for a payload too short or malformed to tell.
bool first_string_equals(const std::uint8_t* payload, std::uint32_t length, std::string_view value);

// Registered on every Participant under kFirstStringFilterClass. Counts the
// evaluations made in this process (readers' and writers' alike).
// Fast DDS's interfaces have no virtual destructor; nothing is deleted through them.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class FirstStringFilterFactory final : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char* filter_class_name, const char* type_name,
                                     const eprosima::fastdds::dds::TopicDataType* data_type,
                                     const char* filter_expression, const ParameterSeq& filter_parameters,
                                     eprosima::fastdds::dds::IContentFilter*& filter_instance) override;
  ReturnCode_t delete_content_filter(const char* filter_class_name,
                                     eprosima::fastdds::dds::IContentFilter* filter_instance) override;

  std::uint64_t evaluations() const { return evaluations_.load(); }

 private:
  std::atomic<std::uint64_t> evaluations_{0};
};
#pragma GCC diagnostic pop

}  // namespace comuros::dds
