#include "comuros/bench/machine.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <fstream>

namespace comuros::bench {

LoadAverage load_average() {
  LoadAverage load;
  std::ifstream in("/proc/loadavg");
  in >> load.one >> load.five >> load.fifteen;
  return load;
}

namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm parts{};
  gmtime_r(&now, &parts);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &parts);
  return buffer;
}

}  // namespace

MachineInfo machine_info() {
  MachineInfo machine;
  machine.cores = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  machine.cpu_model = cpu_model();
  utsname names{};
  if (uname(&names) == 0) machine.kernel = std::string(names.sysname) + " " + names.release;
  machine.build_type = COMUROS_BUILD_TYPE;
  machine.load = load_average();
  machine.started_utc = utc_now();
  return machine;
}

nlohmann::json to_json(const LoadAverage& load) { return {load.one, load.five, load.fifteen}; }

nlohmann::json to_json(const MachineInfo& machine) {
  return {{"cores", machine.cores},         {"cpu_model", machine.cpu_model},
          {"kernel", machine.kernel},       {"build_type", machine.build_type},
          {"load_average", to_json(machine.load)}, {"started_utc", machine.started_utc}};
}

std::string describe(const MachineInfo& machine) {
  char load[64];
  std::snprintf(load, sizeof load, "load %.2f %.2f %.2f", machine.load.one, machine.load.five, machine.load.fifteen);
  return std::to_string(machine.cores) + " cores, " + machine.cpu_model + ", " + machine.kernel + ", " +
         machine.build_type + " build, " + load + ", " + machine.started_utc;
}

}  // namespace comuros::bench
