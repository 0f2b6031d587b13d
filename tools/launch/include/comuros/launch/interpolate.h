// Docker Compose variable interpolation: $NAME, ${NAME}, ${NAME:-default},
// ${NAME-default}, ${NAME:?message}, ${NAME?message}, and $$ for a literal $.
// The same forms Debian's docker-compose (1.29) accepts, so one file means the
// same thing to both.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "comuros/expected.h"

namespace comuros::launch {

// A variable's value, or nullopt when it is not set at all (set-but-empty is "").
using VariableLookup = std::function<std::optional<std::string>(const std::string& name)>;

// Substitutes every reference in `text`. A plain reference to an unset variable
// becomes "" and adds a warning to `warnings` (as docker-compose does); bad
// syntax and ${NAME?message} on an unset variable are errors.
Expected<std::string> interpolate(std::string_view text, const VariableLookup& lookup, std::vector<std::string>& warnings);

}  // namespace comuros::launch
