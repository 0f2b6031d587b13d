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
// Every record is written (write(2)) before append returns, so it survives a
// killed process in any policy. Sync policy, for a power cut:
// - kBeforeEffects (default): sync() calls fdatasync if anything was appended
//   since the last one; the task manager calls it before every effect others
//   can see (an assignment, a chat message, a plan sample, a model request), so
//   nothing anybody saw rests on an unsynced record, with one fdatasync per
//   batch of records instead of one per record;
// - kEveryRecord: fdatasync after each record;
// - kNone: leaves it to the OS (tests and benchmarks).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "comuros/expected.h"
#include "journal.pb.h"

namespace comuros::task_manager {

enum class JournalSync { kBeforeEffects, kEveryRecord, kNone };

// "before-effects", "every-record" or "none"; an error says what is accepted.
Expected<JournalSync> parse_journal_sync(const std::string& text);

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
  // kBeforeEffects: makes every record appended so far durable (fdatasync), if any is not yet.
  Status sync();

  uint64_t last_seq() const { return last_seq_; }
  uint64_t syncs() const { return syncs_; }  // fdatasync calls so far
  bool unsynced() const { return unsynced_; }  // kBeforeEffects: records appended since the last sync
  const std::filesystem::path& path() const { return path_; }

 private:
  Journal(std::filesystem::path path, JournalSync sync) : path_(std::move(path)), sync_(sync) {}
  Status recover();

  std::filesystem::path path_;
  JournalSync sync_;
  int fd_ = -1;
  uint64_t last_seq_ = 0;
  bool unsynced_ = false;
  uint64_t syncs_ = 0;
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
