#include "comuros/task_manager/journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "comuros/clock.h"
#include "comuros/env.h"

namespace comuros::task_manager {

namespace fs = std::filesystem;

namespace {

Error io_error(const fs::path& path, const std::string& what) {
  return make_error(ErrorCode::kFailed, "journal " + path.string() + ": " + what + ": " + std::strerror(errno));
}

void put_varint(std::string& out, uint32_t value) {
  while (value >= 0x80) {
    out.push_back(static_cast<char>((value & 0x7F) | 0x80));
    value >>= 7;
  }
  out.push_back(static_cast<char>(value));
}

// Reads a varint32 at `pos`; false when the buffer ends first or it is too long.
bool get_varint(const std::string& in, size_t& pos, uint32_t& value, bool& truncated) {
  value = 0;
  truncated = false;
  for (int shift = 0; shift < 35; shift += 7) {
    if (pos >= in.size()) {
      truncated = true;
      return false;
    }
    const auto byte = static_cast<uint8_t>(in[pos++]);
    value |= static_cast<uint32_t>(byte & 0x7F) << shift;
    if ((byte & 0x80) == 0) return true;
  }
  return false;
}

void put_fixed32(std::string& out, uint32_t value) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xFF));
}

uint32_t get_fixed32(const std::string& in, size_t pos) {
  uint32_t value = 0;
  for (int i = 0; i < 4; ++i) value |= static_cast<uint32_t>(static_cast<uint8_t>(in[pos + static_cast<size_t>(i)])) << (8 * i);
  return value;
}

constexpr uint32_t kMaxRecordBytes = 64U << 20;

}  // namespace

uint32_t crc32(const std::string& bytes) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t crc = 0xFFFFFFFFU;
  for (char ch : bytes) crc = table[(crc ^ static_cast<uint8_t>(ch)) & 0xFFU] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFU;
}

fs::path default_journal_path() {
  fs::path dir;
  const std::string state = env::string("COMUROS_STATE_DIR", "");
  const std::string xdg = env::string("XDG_STATE_HOME", "");
  const std::string home = env::string("HOME", "/tmp");
  if (!state.empty()) dir = state;
  else if (!xdg.empty()) dir = fs::path(xdg) / "comuros";
  else dir = fs::path(home) / ".local" / "state" / "comuros";
  std::string partition = env::string("COMUROS_PARTITION", "");
  for (char& c : partition) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '-' && c != '_') c = '_';
  }
  return dir / ("task-manager-d" + env::string("COMUROS_DOMAIN", "0") + "-" +
                (partition.empty() ? std::string("default") : partition) + ".journal");
}

Expected<std::unique_ptr<Journal>> Journal::open(const fs::path& path, JournalSync sync) {
  std::unique_ptr<Journal> journal(new Journal(path, sync));
  std::error_code error;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), error);
  if (error) {
    return make_error(ErrorCode::kFailed, "journal " + path.string() + ": cannot create its folder: " + error.message() +
                                              " (choose another file with --journal)");
  }
  journal->fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (journal->fd_ < 0) return io_error(path, "cannot open (choose another file with --journal)");
  if (Status recovered = journal->recover(); !recovered) return recovered.error();
  return journal;
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

Status Journal::recover() {
  std::string data;
  {
    std::ifstream in(path_, std::ios::binary);
    if (!in) return io_error(path_, "cannot read");
    std::ostringstream buffer;
    buffer << in.rdbuf();
    data = buffer.str();
  }
  size_t pos = 0;
  std::string problem;
  while (pos < data.size()) {
    const size_t frame_start = pos;
    uint32_t length = 0;
    bool truncated = false;
    if (!get_varint(data, pos, length, truncated) || length > kMaxRecordBytes) {
      problem = truncated ? "truncated record length at byte " + std::to_string(frame_start)
                          : "corrupt record length at byte " + std::to_string(frame_start);
      pos = frame_start;
      break;
    }
    if (data.size() - pos < static_cast<size_t>(length) + 4) {
      problem = "truncated record at byte " + std::to_string(frame_start) + " (needs " + std::to_string(length + 4) +
                " bytes, " + std::to_string(data.size() - pos) + " left; the process died while writing it)";
      pos = frame_start;
      break;
    }
    const std::string payload = data.substr(pos, length);
    const uint32_t stored = get_fixed32(data, pos + length);
    journal::Record record;
    if (crc32(payload) != stored) {
      problem = "corrupt record at byte " + std::to_string(frame_start) + " (checksum mismatch)";
      pos = frame_start;
      break;
    }
    if (!record.ParseFromString(payload)) {
      problem = "corrupt record at byte " + std::to_string(frame_start) + " (not a journal record)";
      pos = frame_start;
      break;
    }
    if (record.seq() != last_seq_ + 1) {
      problem = "record at byte " + std::to_string(frame_start) + " has sequence number " + std::to_string(record.seq()) +
                ", expected " + std::to_string(last_seq_ + 1);
      pos = frame_start;
      break;
    }
    last_seq_ = record.seq();
    recovered_.push_back(std::move(record));
    pos += static_cast<size_t>(length) + 4;
  }
  if (!problem.empty()) {
    const size_t dropped = data.size() - pos;
    const fs::path saved = path_.string() + ".corrupt-" + std::to_string(static_cast<long long>(wall_now_s()));
    std::ofstream out(saved, std::ios::binary);
    out.write(data.data() + pos, static_cast<std::streamsize>(dropped));
    const bool saved_ok = static_cast<bool>(out);
    out.close();
    if (::ftruncate(fd_, static_cast<off_t>(pos)) != 0) return io_error(path_, "cannot cut the invalid tail");
    recovery_problem_ = "journal " + path_.string() + ": " + problem + "; kept the " + std::to_string(recovered_.size()) +
                        " valid records before it, dropped " + std::to_string(dropped) + " bytes" +
                        (saved_ok ? " (saved to " + saved.string() + ")" : " (could not save them)");
  }
  if (::lseek(fd_, static_cast<off_t>(pos), SEEK_SET) < 0) return io_error(path_, "cannot seek");
  return {};
}

Status Journal::append(journal::Record& record) {
  record.set_seq(last_seq_ + 1);
  record.set_stamp_unix_s(wall_now_s());
  std::string payload;
  if (!record.SerializeToString(&payload)) {
    return make_error(ErrorCode::kInternal, "journal: cannot serialize record " + std::to_string(record.seq()));
  }
  std::string frame;
  put_varint(frame, static_cast<uint32_t>(payload.size()));
  frame += payload;
  put_fixed32(frame, crc32(payload));
  const off_t start = ::lseek(fd_, 0, SEEK_CUR);
  size_t written = 0;
  while (written < frame.size()) {
    const ssize_t n = ::write(fd_, frame.data() + written, frame.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // Leave no half record behind: the next append starts where this one did.
      if (start >= 0 && ::ftruncate(fd_, start) == 0) ::lseek(fd_, start, SEEK_SET);
      return io_error(path_, "cannot write (disk full?)");
    }
    written += static_cast<size_t>(n);
  }
  if (sync_ == JournalSync::kEveryRecord) {
    ++syncs_;
    if (::fdatasync(fd_) != 0) return io_error(path_, "cannot sync to disk");
  }
  unsynced_ = sync_ == JournalSync::kBeforeEffects;
  last_seq_ = record.seq();
  return {};
}

Status Journal::sync() {
  if (!unsynced_) return {};
  ++syncs_;
  if (::fdatasync(fd_) != 0) return io_error(path_, "cannot sync to disk");
  unsynced_ = false;
  return {};
}

Expected<JournalSync> parse_journal_sync(const std::string& text) {
  if (text == "before-effects") return JournalSync::kBeforeEffects;
  if (text == "every-record") return JournalSync::kEveryRecord;
  if (text == "none") return JournalSync::kNone;
  return make_error(ErrorCode::kInvalidArgument,
                    "journal sync '" + text +
                        "' is unknown: use before-effects (fdatasync before anything others see; the default), "
                        "every-record (fdatasync per record) or none");
}

}  // namespace comuros::task_manager
