#pragma once
// glTF 2.0 (.gltf with its buffers, or .glb) through tinygltf.
#include <string>

#include "engine/scene/scene.h"

namespace engine {

// Reads every mesh reachable from the default scene, applying the node hierarchy's
// transforms. Each top-level node (after descending through a single wrapper node without
// a mesh) becomes one object named after the node; its meshes and primitives are merged.
// Coordinates stay in the file's frame (glTF: y up); the caller converts. Textures are not
// read. Throws std::runtime_error naming the file and the reason on malformed input.
Scene LoadGltf(const std::string& path);

}  // namespace engine
