// Interleaves the services' output line by line, each line prefixed with its
// service's name in that service's colour ("task-manager  | ..."), like
// docker-compose's logs. Partial lines wait for their end, so two services
// never mix inside one line.
#pragma once

#include <cstdio>
#include <map>
#include <string>
#include <string_view>

namespace comuros::launch {

class OutputPrefixer {
 public:
  OutputPrefixer(std::FILE* out, bool color) : out_(out), color_(color) {}

  // Registers a service (its colour is picked by order; the widest name sets the padding).
  void add(const std::string& service);
  void feed(const std::string& service, std::string_view bytes);
  // Prints what is left of an unfinished last line (the service exited).
  void flush(const std::string& service);

 private:
  void print_line(const std::string& service, std::string_view line);

  std::FILE* out_;
  bool color_;
  size_t width_ = 0;
  std::map<std::string, int> colors_;
  std::map<std::string, std::string> pending_;
};

}  // namespace comuros::launch
