// The world simulation's snapshot file (comuros-world-sim --snapshot FILE):
// JSON, replaced atomically (write a temporary file, rename), so a process
// killed mid-write leaves the previous snapshot intact.
#pragma once

#include <filesystem>
#include <optional>

#include "comuros/expected.h"
#include "comuros/world/world.h"

namespace comuros::world {

Status save_snapshot(const std::filesystem::path& file, const World::Snapshot& snapshot);
// nullopt when the file does not exist (a first start); an error when it cannot be read.
Expected<std::optional<World::Snapshot>> load_snapshot(const std::filesystem::path& file);

}  // namespace comuros::world
