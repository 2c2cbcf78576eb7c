#pragma once
// The furniture models shipped in assets/furniture, listed in its furniture.tsv.
#include <string>
#include <vector>

#include "engine/scene/scene.h"

namespace engine {

struct FurnitureModel {
  std::string file;  // file name inside the catalogue folder
  std::string role;  // armchair, chair, bed, sofa, lsofa, desk, table, other
  Scene scene;       // loaded (z up, metres), origin at the footprint centre on the floor
};

struct FurnitureCatalog {
  std::string dir;
  std::vector<FurnitureModel> models;
  // Models with the given role, in catalogue order.
  std::vector<const FurnitureModel*> WithRole(const std::string& role) const;
};

// Reads `dir`/furniture.tsv (header line "file role ...", '#' comments) and loads every
// model. Throws std::runtime_error naming the file and line on a bad row or model.
FurnitureCatalog LoadFurnitureCatalog(const std::string& dir);

}  // namespace engine
