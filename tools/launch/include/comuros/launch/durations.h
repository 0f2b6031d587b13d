// Compose duration strings ("10s", "1m30s", "500ms", "1h") and signal names
// ("SIGTERM", "TERM", "15"), as stop_grace_period and stop_signal use them.
#pragma once

#include <chrono>
#include <string_view>

#include "comuros/expected.h"

namespace comuros::launch {

Expected<std::chrono::milliseconds> parse_duration(std::string_view text);
Expected<int> parse_signal(std::string_view text);

}  // namespace comuros::launch
