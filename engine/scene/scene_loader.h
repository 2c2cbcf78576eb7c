#pragma once
// One entry point for every scene format: glTF/GLB, OBJ and PLY, converted to our world
// frame (z up, metres) and checked.
#include <string>

#include "engine/scene/scene.h"

namespace engine {

enum class UpAxis { kAuto, kY, kZ };

struct LoadOptions {
  UpAxis up = UpAxis::kAuto;  // kAuto: glTF and OBJ are y-up, PLY (scans) z-up
  float scale = 1.0f;         // file units to metres
};

// Loads and finalizes (see FinalizeScene) a scene; the format comes from the extension
// (.glb, .gltf, .obj, .ply, any case). Throws std::runtime_error naming the file and the
// reason: missing file, unknown format, malformed content, empty or non-finite geometry,
// huge or degenerate scene.
Scene LoadScene(const std::string& path, const LoadOptions& options = {});

// Converts a y-up point to our z-up world: (x, y, z) -> (x, -z, y).
inline Vec3 YUpToZUp(const Vec3& p) { return {p.x, 0.0f - p.z, p.y}; }  // 0 - z: no -0.0
// The inverse: (x, y, z) -> (x, z, -y).
inline Vec3 ZUpToYUp(const Vec3& p) { return {p.x, p.z, 0.0f - p.y}; }

}  // namespace engine
