// The doorway to toml++: scene files and --set overrides into a typed Scene; unknown keys and wrong types
// are errors naming the file, line and key (and the nearest known key).
#pragma once
#include <string>
#include <vector>

#include "engine/scene.h"

namespace thicket {

// Parses the file, applies "key=value" overrides, the preset, and validates. Throws InputError.
Scene loadScene(const std::string& path, const std::vector<std::string>& overrides);
// A scene from defaults plus overrides only (tests, sweeps).
Scene sceneFromOverrides(const std::vector<std::string>& overrides);
// Range and consistency checks with messages naming the key; called by loadScene.
void validateScene(Scene& s);
// Every key with its value, as TOML.
std::string resolvedToml(const Scene& s);
// All known dotted keys.
std::vector<std::string> knownKeys();

}  // namespace thicket
