// Republishes a recording with its original timing (scaled by a rate), each
// sample on its topic with the topic's QoS, into whatever domain/partition
// the participant is on.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>

#include "comuros/dds/participant.h"
#include "comuros/record/recording_file.h"

namespace comuros::record {

struct PlayOptions {
  double rate = 1.0;  // 2 = twice as fast
  bool loop = false;
  // Before the first sample: wait until every recorded topic has a reader, at
  // most this long (volatile samples written before discovery are lost).
  std::chrono::milliseconds settle{2000};
};

struct PlayResult {
  size_t published = 0;
  size_t rounds = 0;
  std::chrono::milliseconds elapsed{0};
};

// Plays until the end (or forever with `loop`) or until `stop` turns true.
Expected<PlayResult> play(dds::Participant& participant, const Recording& recording, const PlayOptions& options,
                          const std::function<bool()>& stop);

}  // namespace comuros::record
