// comuros-bench-peer --name NAME
// One bare participant of `comuros bench scale`'s raw DDS baseline: the same
// facade, QoS, discovery settings and content filter as a robot agent, and
// nothing else. It takes the assignments addressed to NAME (a writer-side
// filter, as an agent's reader) and answers each one at once, from the
// reader's thread, with an IN_PROGRESS status, until SIGINT/SIGTERM. So the
// benchmark can put the system's discovery, dispatch and idle figures next to
// what DDS alone costs with as many processes (bench_dds_baseline.h).
#include <csignal>
#include <cstdio>
#include <string>

#include "comuros/bench/peer_topics.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/writer.h"
#include "comuros/service/args.h"

int main(int argc, char** argv) {
  namespace dds = comuros::dds;
  namespace service = comuros::service;
  namespace bench = comuros::bench;
  using comuros::TaskAssignment;
  using comuros::TaskStatus;
  auto args = service::Args::parse(argc, argv, {"name"}, 1);
  if (!args || args->get("name").empty()) {
    std::fprintf(stderr, "usage: comuros-bench-peer --name NAME  (%s)\n",
                 args ? "--name is required" : args.error().message.c_str());
    return 2;
  }
  const std::string name = args->get("name");
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);  // before DDS starts its threads
  try {
    dds::Participant participant(dds::ParticipantOptions::from_env("comuros-bench-peer"));
    dds::Writer<TaskStatus> statuses(participant, bench::kPeerStatus);
    dds::Reader<TaskAssignment> assignments(
        participant, bench::kPeerAssignment,
        [&](const TaskAssignment& assignment) {
          TaskStatus status;
          status.robot(name);
          status.task_id(assignment.task_id());
          status.assignment_id(assignment.assignment_id());
          status.state(comuros::TASK_IN_PROGRESS);
          status.stamp(assignment.stamp());
          (void)statuses.write(status);
        },
        {}, {}, dds::Reader<TaskAssignment>::FirstStringFilter{name});
    int received = 0;
    sigwait(&signals, &received);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "comuros-bench-peer %s: %s\n", name.c_str(), error.what());
    return 1;
  }
  return 0;
}
