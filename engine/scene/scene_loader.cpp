#include "engine/scene/scene_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "engine/scene/gltf_loader.h"
#include "engine/scene/obj_loader.h"
#include "engine/scene/ply_loader.h"

namespace engine {

Scene LoadScene(const std::string& path, const LoadOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw std::runtime_error(path + ": no such file");
  if (fs::is_directory(path, ec)) throw std::runtime_error(path + ": is a directory, not a scene file");
  if (!(options.scale > 0) || !std::isfinite(options.scale))
    throw std::runtime_error(path + ": the scale must be a positive number");
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  Scene scene;
  bool y_up = true;
  if (ext == ".glb" || ext == ".gltf") {
    scene = LoadGltf(path);
  } else if (ext == ".obj") {
    scene = LoadObj(path);
  } else if (ext == ".ply") {
    scene = LoadPly(path);
    y_up = false;
  } else {
    throw std::runtime_error(path + ": unknown scene format '" + ext +
                             "' (expected .glb, .gltf, .obj or .ply)");
  }
  if (options.up == UpAxis::kY) y_up = true;
  if (options.up == UpAxis::kZ) y_up = false;
  for (auto& obj : scene.objects)
    for (auto& v : obj.mesh.vertices) {
      if (y_up) v = YUpToZUp(v);  // a proper rotation: the winding is kept
      v *= options.scale;
    }
  scene.source = path;
  FinalizeScene(scene, path);
  return scene;
}

}  // namespace engine
