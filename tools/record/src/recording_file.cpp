#include "comuros/record/recording_file.h"

#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/util/delimited_message_util.h>

namespace comuros::record {

namespace {

constexpr char kMagic[] = "CMRREC1\n";
constexpr size_t kMagicSize = sizeof(kMagic) - 1;

}  // namespace

Expected<std::unique_ptr<RecordingWriter>> RecordingWriter::create(const std::filesystem::path& file, const Header& header) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) return make_error(ErrorCode::kFailed, file.string() + ": cannot create the recording file");
  out.write(kMagic, kMagicSize);
  std::unique_ptr<RecordingWriter> writer(new RecordingWriter(file, std::move(out)));
  Frame frame;
  *frame.mutable_header() = header;
  if (Status written = writer->write_frame(frame); !written) return written.error();
  return writer;
}

Status RecordingWriter::write_frame(const Frame& frame) {
  if (!google::protobuf::util::SerializeDelimitedToOstream(frame, &out_) || !out_.flush()) {
    return make_error(ErrorCode::kFailed, file_.string() + ": write failed (disk full?)");
  }
  return {};
}

Status RecordingWriter::append(const std::string& topic, std::chrono::nanoseconds offset, const std::string& cdr) {
  Frame frame;
  Sample* sample = frame.mutable_sample();
  sample->set_topic(topic);
  sample->set_offset_ns(offset.count());
  sample->set_cdr(cdr);
  std::lock_guard<std::mutex> lock(mutex_);
  if (Status written = write_frame(frame); !written) return written;
  ++samples_;
  return {};
}

size_t RecordingWriter::samples() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return samples_;
}

Expected<Recording> read_recording(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return make_error(ErrorCode::kNotFound, file.string() + ": cannot open the recording (no such file?)");
  char magic[kMagicSize];
  if (!in.read(magic, kMagicSize) || std::string(magic, kMagicSize) != kMagic) {
    return make_error(ErrorCode::kInvalidArgument,
                      file.string() + ": not a comuros recording (it does not start with CMRREC1; make one with comuros record)");
  }
  google::protobuf::io::IstreamInputStream stream(&in);
  Recording recording;
  bool header_seen = false;
  while (true) {
    Frame frame;
    bool clean_eof = false;
    const int64_t at = static_cast<int64_t>(kMagicSize) + stream.ByteCount();
    if (!google::protobuf::util::ParseDelimitedFromZeroCopyStream(&frame, &stream, &clean_eof)) {
      if (clean_eof) break;
      if (!header_seen) {
        return make_error(ErrorCode::kInvalidArgument, file.string() + ": the header frame at byte " + std::to_string(at) +
                                                           " is damaged; not a usable recording");
      }
      recording.warning = file.string() + ": the frame at byte " + std::to_string(at) + " is cut short or damaged; kept the " +
                          std::to_string(recording.samples.size()) + " samples before it";
      break;
    }
    if (!header_seen) {
      if (!frame.has_header()) {
        return make_error(ErrorCode::kInvalidArgument, file.string() + ": the first frame is not a header");
      }
      recording.header = frame.header();
      if (recording.header.version() != 1) {
        return make_error(ErrorCode::kInvalidArgument, file.string() + ": recording format version " +
                                                           std::to_string(recording.header.version()) +
                                                           " is not supported (this build reads version 1)");
      }
      header_seen = true;
      continue;
    }
    if (!frame.has_sample()) {
      return make_error(ErrorCode::kInvalidArgument, file.string() + ": frame at byte " + std::to_string(at) +
                                                         " is a second header; the file is damaged");
    }
    recording.samples.push_back(frame.sample());
  }
  if (!header_seen) return make_error(ErrorCode::kInvalidArgument, file.string() + ": empty recording (no header)");
  return recording;
}

}  // namespace comuros::record
