// Reading and writing recording files (format: proto/recording.proto).
#pragma once

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "comuros/expected.h"
#include "recording.pb.h"

namespace comuros::record {

// Appends samples; safe to call from several reader threads. Every frame is
// flushed at once, so a recorder stopped by SIGKILL loses at most the frame
// being written.
class RecordingWriter {
 public:
  static Expected<std::unique_ptr<RecordingWriter>> create(const std::filesystem::path& file, const Header& header);
  Status append(const std::string& topic, std::chrono::nanoseconds offset, const std::string& cdr);
  size_t samples() const;

 private:
  RecordingWriter(std::filesystem::path file, std::ofstream out) : file_(std::move(file)), out_(std::move(out)) {}
  Status write_frame(const Frame& frame);

  std::filesystem::path file_;
  mutable std::mutex mutex_;
  std::ofstream out_;
  size_t samples_ = 0;
};

struct Recording {
  Header header;
  std::vector<Sample> samples;  // in file (= receive) order
  std::string warning;          // e.g. a cut-off last frame; "" when the file is whole
};

// Reads a whole file. Errors say which file and byte and why.
Expected<Recording> read_recording(const std::filesystem::path& file);

}  // namespace comuros::record
