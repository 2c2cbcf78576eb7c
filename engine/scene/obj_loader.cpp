#include "engine/scene/obj_loader.h"

#include <tiny_obj_loader.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <unordered_map>

namespace engine {

Scene LoadObj(const std::string& path) {
  if (!std::ifstream(path)) throw std::runtime_error(path + ": cannot open the file");
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;  // tinyobj fills white when absent; use materials
  config.mtl_search_path = std::filesystem::path(path).parent_path().string();
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) {
    std::string err = reader.Error();
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw std::runtime_error(path + ": not a valid OBJ file" + (err.empty() ? "" : ": " + err));
  }
  const auto& attrib = reader.GetAttrib();
  const auto& materials = reader.GetMaterials();
  const size_t nv = attrib.vertices.size() / 3;
  const bool has_colors = attrib.colors.size() == attrib.vertices.size();

  Scene scene;
  scene.source = path;
  std::map<std::string, int> name_count;
  const std::string stem = std::filesystem::path(path).stem().string();
  for (size_t s = 0; s < reader.GetShapes().size(); ++s) {
    const auto& shape = reader.GetShapes()[s];
    SceneObject obj;
    obj.name = shape.name.empty() ? stem + (s ? "_" + std::to_string(s) : "") : shape.name;
    if (int k = ++name_count[obj.name]; k > 1) obj.name += "_" + std::to_string(k);
    if (!shape.mesh.material_ids.empty()) {
      const int m = shape.mesh.material_ids[0];
      if (m >= 0 && m < static_cast<int>(materials.size()))
        obj.base_color = {materials[m].diffuse[0], materials[m].diffuse[1], materials[m].diffuse[2]};
    }
    std::unordered_map<int, uint32_t> local;  // file vertex -> object vertex
    auto vertex = [&](int v) -> uint32_t {
      if (v < 0 || static_cast<size_t>(v) >= nv)
        throw std::runtime_error(path + ": object '" + obj.name + "' uses vertex " +
                                 std::to_string(v + 1) + " of " + std::to_string(nv));
      auto [it, inserted] = local.emplace(v, static_cast<uint32_t>(obj.mesh.vertices.size()));
      if (inserted) {
        obj.mesh.vertices.push_back({attrib.vertices[3 * v], attrib.vertices[3 * v + 1],
                                     attrib.vertices[3 * v + 2]});
        obj.mesh.colors.push_back(has_colors ? Vec3{attrib.colors[3 * v], attrib.colors[3 * v + 1],
                                                    attrib.colors[3 * v + 2]}
                                             : obj.base_color);
      }
      return it->second;
    };
    size_t offset = 0;
    for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      const size_t n = shape.mesh.num_face_vertices[f];
      if (offset + n > shape.mesh.indices.size())
        throw std::runtime_error(path + ": object '" + obj.name + "' has a truncated face");
      for (size_t k = 1; k + 1 < n; ++k)  // fan (tinyobj already triangulates)
        obj.mesh.triangles.push_back({vertex(shape.mesh.indices[offset].vertex_index),
                                      vertex(shape.mesh.indices[offset + k].vertex_index),
                                      vertex(shape.mesh.indices[offset + k + 1].vertex_index)});
      offset += n;
    }
    if (obj.mesh.triangles.empty()) continue;
    SetCategory(obj, GuessCategory(obj.name));
    scene.objects.push_back(std::move(obj));
  }
  if (scene.objects.empty()) throw std::runtime_error(path + ": the file has no faces");
  return scene;
}

}  // namespace engine
