// Where a service's command[0] is found: the project's executables next to
// the `comuros` binary first (so a compose file written for the container,
// where they are on PATH, runs the same build locally), then PATH.
#pragma once

#include <filesystem>
#include <string>

#include "comuros/expected.h"

namespace comuros::launch {

// A name with a '/' is used as given; otherwise `bin_dir`/name, then PATH.
Expected<std::filesystem::path> resolve_program(const std::string& name, const std::filesystem::path& bin_dir);

}  // namespace comuros::launch
