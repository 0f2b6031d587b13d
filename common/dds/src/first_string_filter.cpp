#include "comuros/dds/first_string_filter.h"

#include <bit>
#include <cstring>
#include <string>

namespace comuros::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

// Deleted as itself only (delete_content_filter), never through the interface.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class FirstStringFilter final : public fdds::IContentFilter {
 public:
  explicit FirstStringFilter(std::atomic<std::uint64_t>& evaluations) : evaluations_(evaluations) {}

  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    evaluations_.fetch_add(1, std::memory_order_relaxed);
    return first_string_equals(payload.data, payload.length, value_);
  }

  std::string value_;

 private:
  std::atomic<std::uint64_t>& evaluations_;
};
#pragma GCC diagnostic pop

}  // namespace

bool first_string_equals(const std::uint8_t* payload, std::uint32_t length, std::string_view value) {
  // Encapsulation (RTPS 10.5, XTypes 7.6.3.1.2): plain CDR (0x00, 0x01) as
  // Fast DDS writes, or XCDR2 (0x10, 0x11) as another vendor may write a final
  // type, both with the first member right after it; XCDR2 with a delimiter
  // (0x14, 0x15, appendable types) has a 4-byte DHEADER first. The low bit is
  // the byte order. Parameter lists (mutable types) are not read: false.
  constexpr std::uint32_t kHeader = 4;
  if (payload == nullptr || length < kHeader + 4 || payload[0] != 0) return false;
  std::uint32_t offset = kHeader;
  switch (payload[1] & ~1U) {
    case 0x00:
    case 0x10: break;
    case 0x14: offset += 4; break;
    default: return false;
  }
  if (length < offset + 4) return false;
  std::uint32_t size = 0;
  std::memcpy(&size, payload + offset, 4);
  const bool little = (payload[1] & 1U) != 0;
  if (little != (std::endian::native == std::endian::little)) size = __builtin_bswap32(size);
  // The length counts the terminating NUL.
  if (size == 0 || size - 1 != value.size() || size > length - offset - 4) return false;
  return std::memcmp(payload + offset + 4, value.data(), value.size()) == 0;
}

FirstStringFilterFactory::ReturnCode_t FirstStringFilterFactory::create_content_filter(const char* filter_class_name, const char*,
                                                             const fdds::TopicDataType*, const char* filter_expression,
                                                             const ParameterSeq& filter_parameters,
                                                             fdds::IContentFilter*& filter_instance) {
  if (filter_class_name == nullptr || std::strcmp(filter_class_name, kFirstStringFilterClass) != 0)
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  // One parameter, the wanted string. A null expression only updates the
  // parameters of an existing filter.
  if (filter_parameters.length() != 1 || (filter_expression == nullptr && filter_instance == nullptr))
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  auto* filter = filter_instance != nullptr ? static_cast<FirstStringFilter*>(filter_instance)
                                            : new FirstStringFilter(evaluations_);
  filter->value_ = filter_parameters[0];
  filter_instance = filter;
  return ReturnCode_t::RETCODE_OK;
}

FirstStringFilterFactory::ReturnCode_t FirstStringFilterFactory::delete_content_filter(const char*, fdds::IContentFilter* filter_instance) {
  delete static_cast<FirstStringFilter*>(filter_instance);
  return ReturnCode_t::RETCODE_OK;
}

}  // namespace comuros::dds
