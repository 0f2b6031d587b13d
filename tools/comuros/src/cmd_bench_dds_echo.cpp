// `comuros bench dds-echo`: the far end of the latency benchmark's raw DDS
// round trip (bench_round_trip.h). Writes every ping back as a pong from the
// reader's thread, as a service's reader would, until SIGINT/SIGTERM.
#include <csignal>

#include "bench_registry.h"
#include "bench_round_trip.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/writer.h"

namespace comuros::cli {
namespace {

int bench_dds_echo(int, char**) {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);  // before DDS starts its threads
  dds::Participant participant(dds::ParticipantOptions::from_env("comuros-bench-dds-echo"));
  dds::Writer<UserCommand> pong(participant, kBenchPong);
  dds::Reader<UserCommand> ping(participant, kBenchPing, [&](const UserCommand& sample) { (void)pong.write(sample); });
  int received = 0;
  sigwait(&signals, &received);
  return 0;
}

const bool registered = register_benchmark(
    "dds-echo", {"", "(helper of bench latency) echoes comuros/bench/ping on comuros/bench/pong until stopped", bench_dds_echo});

}  // namespace
}  // namespace comuros::cli
