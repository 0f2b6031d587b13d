// Which alive writers each instance of a reader has, so a reader can say when
// an instance has lost its last writer. Fast DDS 2.9.1 moves such an instance
// to NOT_ALIVE_NO_WRITERS internally but never hands the reader a sample for
// it (take() returns nothing once the instance's samples are taken), so the
// DDS instance state alone cannot tell a robot is gone; this bookkeeping,
// fed from the reader's samples and its liveliness / matched-writer status,
// can (docs/dds.md, "Gone instances").
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <set>
#include <vector>

namespace comuros::dds {

// The 16 bytes of a Fast DDS InstanceHandle_t: an instance key hash, or a
// writer's GUID (SampleInfo::publication_handle, status last_publication_handle).
using HandleBytes = std::array<uint8_t, 16>;

class InstanceWriters {
 public:
  // A valid sample of `instance` came from `writer`: the writer is alive for it.
  void wrote(const HandleBytes& instance, const HandleBytes& writer);
  // The instance was disposed or unregistered on the wire: no longer tracked.
  void forget(const HandleBytes& instance);
  // `writer` lost liveliness or was unmatched. Returns the instances it was
  // the last alive writer of (each reported once: a writer must write an
  // instance again to count for it again).
  std::vector<HandleBytes> writer_lost(const HandleBytes& writer);

 private:
  std::mutex mutex_;
  std::map<HandleBytes, std::set<HandleBytes>> writers_of_;  // instance -> its alive writers
};

}  // namespace comuros::dds
