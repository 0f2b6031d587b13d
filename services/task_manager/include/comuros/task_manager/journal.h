// The task manager's write-ahead journal: every accepted command, event,
// trigger, plan revision, dispatch and status transition is appended here
// (and synced to disk) before the task manager acts on it.
//
// File format: a sequence of frames, each
//   varint32 length | `length` bytes of a serialized journal.Record | fixed32 CRC-32 (little endian) of those bytes
// Records carry a sequence number that increases by one per record.
//
// Recovery (open): every complete frame with a good checksum and the next
// sequence number is kept. The first frame that is truncated (a crash while
// writing) or corrupt ends the valid prefix: the bytes from there on are
// copied to FILE.corrupt-<unix time> and cut from the journal, and
// recovery_problem() says what happened, where, and what was kept.
//
// Sync policy: kEveryRecord (default) calls fdatasync after each record, so
// an acknowledged record survives a power cut; kNone leaves it to the OS
// (survives a killed process, not a power cut; for tests and benchmarks).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "comuros/expected.h"
#include "journal.pb.h"

namespace comuros::task_manager {

enum class JournalSync { kEveryRecord, kNone };

class Journal {
 public:
  // Opens (creating the file and its folder if needed) and recovers the records.
  static Expected<std::unique_ptr<Journal>> open(const std::filesystem::path& path, JournalSync sync);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // Records read at open, in order.
  const std::vector<journal::Record>& recovered() const { return recovered_; }
  // Frees them once applied: a long mission's records must not stay in memory.
  void release_recovered() { std::vector<journal::Record>().swap(recovered_); }
  // "" when the file was clean; otherwise what was dropped and why.
  const std::string& recovery_problem() const { return recovery_problem_; }

  // Sets seq and stamp, writes the frame, syncs per policy. On error nothing is
  // considered accepted (the caller must not act on the record).
  Status append(journal::Record& record);

  uint64_t last_seq() const { return last_seq_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  Journal(std::filesystem::path path, JournalSync sync) : path_(std::move(path)), sync_(sync) {}
  Status recover();

  std::filesystem::path path_;
  JournalSync sync_;
  int fd_ = -1;
  uint64_t last_seq_ = 0;
  std::vector<journal::Record> recovered_;
  std::string recovery_problem_;
};

// CRC-32 (IEEE 802.3), as used in the frames.
uint32_t crc32(const std::string& bytes);

// The journal used when --journal is not given:
// $COMUROS_STATE_DIR, else $XDG_STATE_HOME/comuros, else ~/.local/state/comuros,
// then task-manager-d<domain>-<partition>.journal.
std::filesystem::path default_journal_path();

}  // namespace comuros::task_manager
