// Pixel history (scene/pixel_history.hpp) as JSON and as text: what `tessera inspect` prints.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "scene/pixel_history.hpp"

namespace tessera::apps {

/// The history as JSON (schema: README.md, "Pixel history"). Floats are written as the shortest
/// decimal that reads back as the same float; a non-finite value as null.
nlohmann::json history_json(const scene::PixelHistory& history);
/// The history as text for a terminal: passes, draws, fragments, then the targets.
std::string history_text(const scene::PixelHistory& history);

}  // namespace tessera::apps
