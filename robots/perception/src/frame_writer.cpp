#include "comuros/perception/frame_writer.h"

#include <cstdio>
#include <system_error>

#include "comuros/perception/image_files.h"

namespace comuros::perception {

Expected<FrameWriter> FrameWriter::open(const std::filesystem::path& directory, const std::string& robot) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error || !std::filesystem::is_directory(directory)) {
    return make_error(ErrorCode::kInvalidArgument, "--frames-dir " + directory.string() + ": cannot create the folder (" +
                                                       (error ? error.message() : "not a folder") +
                                                       "); give a writable folder");
  }
  return FrameWriter(directory, robot);
}

Status FrameWriter::write(const Frame& frame) {
  char name[64];
  std::snprintf(name, sizeof name, "-%06llu.png", static_cast<unsigned long long>(count_));
  const std::filesystem::path path = dir_ / (robot_ + name);
  cv::Mat annotated;
  try {
    annotated = Observer::annotate(frame);
  } catch (const cv::Exception& e) {
    return make_error(ErrorCode::kFailed, "cannot write frame " + path.string() + ": " + e.what());
  }
  if (Status written = write_png(path, annotated); !written) return written;
  ++count_;
  return {};
}

}  // namespace comuros::perception
