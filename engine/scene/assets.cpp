#include "engine/scene/assets.h"

#include <cstdlib>
#include <filesystem>

#ifndef DIP_DEFAULT_ASSET_DIR
#define DIP_DEFAULT_ASSET_DIR "assets"
#endif

namespace engine {

std::string AssetDir() {
  const char* env = std::getenv("DIP_ASSETS");
  return env && *env ? std::string(env) : std::string(DIP_DEFAULT_ASSET_DIR);
}

std::string DefaultScenePath(const std::string& assets_dir) {
  return (std::filesystem::path(assets_dir) / "scenes" / "room_tri_living_room_furnished.glb")
      .string();
}

std::string FurnitureDir(const std::string& assets_dir) {
  return (std::filesystem::path(assets_dir) / "furniture").string();
}

std::string CacheDir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return (std::filesystem::path(xdg) / "dip-studio").string();
  if (const char* home = std::getenv("HOME"); home && *home)
    return (std::filesystem::path(home) / ".cache" / "dip-studio").string();
  return "";
}

}  // namespace engine
