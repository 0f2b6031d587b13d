// trim_heap gives freed heap pages back: 64 MB of small blocks, freed below one
// block still in use at the top of the heap (so free() alone cannot shrink it),
// stay resident until the trim.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "comuros/heap_trim.h"

namespace comuros {
namespace {

long resident_kb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

TEST(HeapTrim, FreedPagesBelowALiveBlockGoBackToTheSystem) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's allocator keeps freed memory in quarantine; glibc's trim does not apply";
#endif
  constexpr size_t kBlock = 4096, kBlocks = 16384;  // 64 MB, each block under the mmap threshold
  std::vector<std::unique_ptr<char[]>> blocks;
  blocks.reserve(kBlocks);
  for (size_t i = 0; i < kBlocks; ++i) {
    blocks.emplace_back(new char[kBlock]);
    for (size_t b = 0; b < kBlock; b += 512) blocks.back()[b] = static_cast<char>(i);  // touch every page
  }
  auto pin = std::make_unique<char[]>(kBlock);  // at the top: the heap cannot shrink past it
  pin[0] = 1;
  const long filled = resident_kb();
  blocks.clear();
  const long freed = resident_kb();
  trim_heap();
  const long trimmed = resident_kb();
  ASSERT_GT(filled, 0);
  EXPECT_GT(freed, filled - 16 * 1024) << "free() alone gave most pages back; the test shows nothing";
  EXPECT_LT(trimmed, freed - 32 * 1024) << "filled " << filled << " kB, freed " << freed << " kB, trimmed " << trimmed << " kB";
}

TEST(HeapTrim, ThePeriodComesFromTheEnvironmentAndDefaultsToAMinute) {
  // Read once per process; this test binary does not set COMUROS_HEAP_TRIM_S.
  EXPECT_EQ(heap_trim_period(), std::chrono::seconds(60));
}

}  // namespace
}  // namespace comuros
