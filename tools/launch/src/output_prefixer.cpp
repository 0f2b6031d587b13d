#include "comuros/launch/output_prefixer.h"

#include <algorithm>

namespace comuros::launch {

namespace {

// Cyan, yellow, green, magenta, blue, then the bright variants (docker-compose's order).
constexpr int kColors[] = {36, 33, 32, 35, 34, 96, 93, 92, 95, 94};
constexpr size_t kMaxPending = 64 * 1024;  // a "line" longer than this is printed in pieces

}  // namespace

void OutputPrefixer::add(const std::string& service) {
  if (colors_.count(service) != 0) return;
  const int index = static_cast<int>(colors_.size());
  colors_[service] = kColors[static_cast<size_t>(index) % (sizeof(kColors) / sizeof(kColors[0]))];
  width_ = std::max(width_, service.size());
}

void OutputPrefixer::print_line(const std::string& service, std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  const int padding = static_cast<int>(width_ - std::min(width_, service.size()));
  if (color_) {
    std::fprintf(out_, "\033[%dm%s%*s |\033[0m %.*s\n", colors_[service], service.c_str(), padding, "",
                 static_cast<int>(line.size()), line.data());
  } else {
    std::fprintf(out_, "%s%*s | %.*s\n", service.c_str(), padding, "", static_cast<int>(line.size()), line.data());
  }
}

void OutputPrefixer::feed(const std::string& service, std::string_view bytes) {
  std::string& pending = pending_[service];
  pending.append(bytes);
  size_t start = 0;
  for (size_t newline = pending.find('\n'); newline != std::string::npos; newline = pending.find('\n', start)) {
    print_line(service, std::string_view(pending).substr(start, newline - start));
    start = newline + 1;
  }
  pending.erase(0, start);
  if (pending.size() >= kMaxPending) {
    print_line(service, pending);
    pending.clear();
  }
  std::fflush(out_);
}

void OutputPrefixer::flush(const std::string& service) {
  std::string& pending = pending_[service];
  if (!pending.empty()) print_line(service, pending);
  pending.clear();
  std::fflush(out_);
}

}  // namespace comuros::launch
