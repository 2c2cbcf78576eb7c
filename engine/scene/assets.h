#pragma once
// Where the shipped assets and the user's cache live.
#include <string>

namespace engine {

// $DIP_ASSETS when set, else the assets/ folder this build was configured with.
std::string AssetDir();
// The default scene (the furnished living room) under `assets_dir`.
std::string DefaultScenePath(const std::string& assets_dir = AssetDir());
// The furniture models folder under `assets_dir`.
std::string FurnitureDir(const std::string& assets_dir = AssetDir());
// $XDG_CACHE_HOME/dip-studio, else ~/.cache/dip-studio (not created here); "" when
// neither variable is set.
std::string CacheDir();

}  // namespace engine
