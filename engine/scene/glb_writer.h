#pragma once
// Writes a scene as a binary glTF (GLB), y up as glTF wants: one node per object with its
// name, a mesh with positions and indices, and a material with the base colour.
#include <string>

#include "engine/scene/scene.h"

namespace engine {

// Throws std::runtime_error naming the file if it cannot be written.
void WriteGlb(const Scene& scene, const std::string& path);

}  // namespace engine
