// The journal keeps every record across reopen, and recovers the valid prefix
// of a truncated or corrupt file, saying what it dropped.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>

#include "comuros/task_manager/journal.h"
#include "comuros/task_manager/records.h"

namespace comuros::task_manager {
namespace {

namespace fs = std::filesystem;

struct TempJournal {
  fs::path path = fs::temp_directory_path() / ("comuros-journal-" + std::to_string(getpid()) + "-" +
                                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  TempJournal() { fs::remove(path); }
  ~TempJournal() {
    std::error_code ignored;
    fs::remove(path, ignored);
    for (const auto& entry : fs::directory_iterator(path.parent_path(), ignored)) {
      if (entry.path().string().rfind(path.string() + ".corrupt-", 0) == 0) fs::remove(entry.path(), ignored);
    }
  }
};

void write_three(const fs::path& path) {
  auto journal = Journal::open(path, JournalSync::kEveryRecord);
  ASSERT_TRUE(journal) << journal.error().message;
  for (const char* step : {"t1", "t2", "t3"}) {
    auto record = dispatched_record(step);
    ASSERT_TRUE((*journal)->append(record));
  }
}

TEST(Journal, RecordsSurviveReopenInOrder) {
  TempJournal file;
  write_three(file.path);
  auto journal = Journal::open(file.path, JournalSync::kNone);
  ASSERT_TRUE(journal) << journal.error().message;
  ASSERT_EQ((*journal)->recovered().size(), 3u);
  EXPECT_EQ((*journal)->recovered()[2].dispatched().step(), "t3");
  EXPECT_EQ((*journal)->last_seq(), 3u);
  EXPECT_TRUE((*journal)->recovery_problem().empty());
  auto more = status_record("t1", "waffle", TASK_COMPLETED, "done");
  ASSERT_TRUE((*journal)->append(more));
  EXPECT_EQ(more.seq(), 4u);
}

TEST(Journal, BeforeEffectsWritesEachRecordAtOnceAndSyncsOnlyWhatIsNotOnDiskYet) {
  TempJournal file;
  {
    auto journal = Journal::open(file.path, JournalSync::kBeforeEffects);
    ASSERT_TRUE(journal) << journal.error().message;
    for (const char* step : {"t1", "t2", "t3"}) {
      auto record = dispatched_record(step);
      ASSERT_TRUE((*journal)->append(record));
    }
    EXPECT_EQ((*journal)->syncs(), 0u) << "no fdatasync per record";
    ASSERT_TRUE((*journal)->sync());
    ASSERT_TRUE((*journal)->sync());
    EXPECT_EQ((*journal)->syncs(), 1u) << "one for the three, none when nothing is new";
    auto more = status_record("t1", "waffle", TASK_COMPLETED, "done");
    ASSERT_TRUE((*journal)->append(more));
    ASSERT_TRUE((*journal)->sync());
    EXPECT_EQ((*journal)->syncs(), 2u);
    auto unsynced = status_record("t2", "waffle", TASK_COMPLETED, "done");
    ASSERT_TRUE((*journal)->append(unsynced));
  }  // closed without a sync, as by kill -9: the records were written all the same
  auto reopened = Journal::open(file.path, JournalSync::kNone);
  ASSERT_TRUE(reopened) << reopened.error().message;
  EXPECT_EQ((*reopened)->recovered().size(), 5u);
}

TEST(Journal, EveryRecordSyncsEachRecordAndTheSyncPolicyIsParsedWithAClearError) {
  TempJournal file;
  write_three(file.path);
  auto journal = Journal::open(file.path, JournalSync::kEveryRecord);
  ASSERT_TRUE(journal) << journal.error().message;
  auto more = status_record("t1", "waffle", TASK_COMPLETED, "done");
  ASSERT_TRUE((*journal)->append(more));
  EXPECT_EQ((*journal)->syncs(), 1u);
  EXPECT_EQ(*parse_journal_sync("before-effects"), JournalSync::kBeforeEffects);
  EXPECT_EQ(*parse_journal_sync("every-record"), JournalSync::kEveryRecord);
  EXPECT_EQ(*parse_journal_sync("none"), JournalSync::kNone);
  const auto bad = parse_journal_sync("always");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("'always'"), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("before-effects"), std::string::npos) << bad.error().message;
}

TEST(Journal, TruncatedTailIsCutAndReported) {
  TempJournal file;
  write_three(file.path);
  fs::resize_file(file.path, fs::file_size(file.path) - 3);  // a crash while writing the last record
  auto journal = Journal::open(file.path, JournalSync::kNone);
  ASSERT_TRUE(journal) << journal.error().message;
  EXPECT_EQ((*journal)->recovered().size(), 2u);
  EXPECT_NE((*journal)->recovery_problem().find("truncated record"), std::string::npos) << (*journal)->recovery_problem();
  EXPECT_NE((*journal)->recovery_problem().find("kept the 2 valid records"), std::string::npos);
  auto next = dispatched_record("t9");
  ASSERT_TRUE((*journal)->append(next));
  EXPECT_EQ(next.seq(), 3u);
  auto reopened = Journal::open(file.path, JournalSync::kNone);
  ASSERT_TRUE(reopened);
  EXPECT_EQ((*reopened)->recovered().size(), 3u) << "appends after recovery continue a clean file";
  EXPECT_TRUE((*reopened)->recovery_problem().empty());
}

TEST(Journal, CorruptRecordEndsTheValidPrefix) {
  TempJournal file;
  write_three(file.path);
  {
    std::fstream io(file.path, std::ios::in | std::ios::out | std::ios::binary);
    io.seekp(static_cast<std::streamoff>(fs::file_size(file.path) / 2));
    io.put('\x7f');
  }
  auto journal = Journal::open(file.path, JournalSync::kNone);
  ASSERT_TRUE(journal) << journal.error().message;
  EXPECT_LT((*journal)->recovered().size(), 3u);
  EXPECT_NE((*journal)->recovery_problem().find("corrupt record"), std::string::npos) << (*journal)->recovery_problem();
  EXPECT_NE((*journal)->recovery_problem().find("saved to"), std::string::npos);
}

TEST(Journal, UnwritableLocationIsAClearError) {
  auto journal = Journal::open("/proc/comuros-no-such-dir/tm.journal", JournalSync::kNone);
  ASSERT_FALSE(journal);
  EXPECT_NE(journal.error().message.find("--journal"), std::string::npos) << journal.error().message;
}

TEST(Journal, Crc32MatchesTheStandardCheckValue) { EXPECT_EQ(crc32("123456789"), 0xCBF43926U); }

}  // namespace
}  // namespace comuros::task_manager
