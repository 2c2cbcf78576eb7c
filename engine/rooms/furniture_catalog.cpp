#include "engine/rooms/furniture_catalog.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "engine/scene/scene_loader.h"

namespace engine {

std::vector<const FurnitureModel*> FurnitureCatalog::WithRole(const std::string& role) const {
  std::vector<const FurnitureModel*> out;
  for (const auto& m : models)
    if (m.role == role) out.push_back(&m);
  return out;
}

FurnitureCatalog LoadFurnitureCatalog(const std::string& dir) {
  static const std::set<std::string> kRoles = {"armchair", "chair", "bed", "sofa", "lsofa", "desk", "table", "other"};
  const std::string path = (std::filesystem::path(dir) / "furniture.tsv").string();
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the furniture catalogue");
  FurnitureCatalog cat;
  cat.dir = dir;
  std::string line;
  int line_no = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string file, role;
    std::getline(ls, file, '\t');
    std::getline(ls, role, '\t');
    if (!header) {
      if (file != "file" || role != "role")
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": expected the header 'file<TAB>role...'");
      header = true;
      continue;
    }
    if (file.empty() || !kRoles.count(role))
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": bad row (file '" + file + "', role '" + role + "')");
    FurnitureModel m;
    m.file = file;
    m.role = role;
    m.scene = LoadScene((std::filesystem::path(dir) / file).string());
    cat.models.push_back(std::move(m));
  }
  if (cat.models.empty()) throw std::runtime_error(path + ": the catalogue lists no models");
  return cat;
}

}  // namespace engine
