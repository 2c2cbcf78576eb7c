#pragma once
// Wavefront OBJ through tinyobjloader.
#include <string>

#include "engine/scene/scene.h"

namespace engine {

// Each OBJ object/group ("o" / "g") becomes one object; polygons are triangulated; the
// material's diffuse colour is the base colour. Coordinates stay in the file's frame.
// Throws std::runtime_error naming the file and the reason.
Scene LoadObj(const std::string& path);

}  // namespace engine
