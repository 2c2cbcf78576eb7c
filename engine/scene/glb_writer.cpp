#include "engine/scene/glb_writer.h"

#include <tiny_gltf.h>

#include <cstring>
#include <stdexcept>

#include "engine/scene/scene_loader.h"

namespace engine {
namespace {

template <typename T>
size_t Append(std::vector<unsigned char>& buf, const T* data, size_t bytes) {
  while (buf.size() % 4) buf.push_back(0);  // glTF wants 4-byte aligned views
  const size_t offset = buf.size();
  buf.resize(offset + bytes);
  std::memcpy(buf.data() + offset, data, bytes);
  return offset;
}

}  // namespace

void WriteGlb(const Scene& scene, const std::string& path) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "DIP Studio";
  tinygltf::Buffer buffer;
  tinygltf::Scene gscene;
  for (const SceneObject& obj : scene.objects) {
    if (obj.mesh.triangles.empty()) continue;
    std::vector<float> pos;
    pos.reserve(obj.mesh.vertices.size() * 3);
    Aabb box;
    for (const Vec3& v : obj.mesh.vertices) {
      const Vec3 y = ZUpToYUp(v);  // a proper rotation: the winding is kept
      pos.insert(pos.end(), {y.x, y.y, y.z});
      box.Add(y);
    }
    tinygltf::BufferView pv;
    pv.buffer = 0;
    pv.byteOffset = Append(buffer.data, pos.data(), pos.size() * sizeof(float));
    pv.byteLength = pos.size() * sizeof(float);
    pv.target = TINYGLTF_TARGET_ARRAY_BUFFER;
    tinygltf::BufferView iv;
    iv.buffer = 0;
    iv.byteOffset = Append(buffer.data, obj.mesh.triangles.data(), obj.mesh.triangles.size() * 3 * sizeof(uint32_t));
    iv.byteLength = obj.mesh.triangles.size() * 3 * sizeof(uint32_t);
    iv.target = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;
    model.bufferViews.push_back(pv);
    model.bufferViews.push_back(iv);

    tinygltf::Accessor pa;
    pa.bufferView = static_cast<int>(model.bufferViews.size()) - 2;
    pa.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    pa.count = obj.mesh.vertices.size();
    pa.type = TINYGLTF_TYPE_VEC3;
    pa.minValues = {box.lo.x, box.lo.y, box.lo.z};
    pa.maxValues = {box.hi.x, box.hi.y, box.hi.z};
    tinygltf::Accessor ia;
    ia.bufferView = static_cast<int>(model.bufferViews.size()) - 1;
    ia.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    ia.count = obj.mesh.triangles.size() * 3;
    ia.type = TINYGLTF_TYPE_SCALAR;
    model.accessors.push_back(pa);
    model.accessors.push_back(ia);

    tinygltf::Material mat;
    mat.name = obj.name;
    mat.pbrMetallicRoughness.baseColorFactor = {obj.base_color.x, obj.base_color.y, obj.base_color.z, 1.0};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.pbrMetallicRoughness.roughnessFactor = 0.8;
    model.materials.push_back(mat);

    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = static_cast<int>(model.accessors.size()) - 2;
    prim.indices = static_cast<int>(model.accessors.size()) - 1;
    prim.material = static_cast<int>(model.materials.size()) - 1;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh mesh;
    mesh.name = obj.name;
    mesh.primitives.push_back(prim);
    model.meshes.push_back(mesh);

    tinygltf::Node node;
    node.name = obj.name;
    node.mesh = static_cast<int>(model.meshes.size()) - 1;
    model.nodes.push_back(node);
    gscene.nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
  }
  if (gscene.nodes.empty()) throw std::runtime_error(path + ": nothing to write (the scene has no triangles)");
  model.buffers.push_back(buffer);
  model.scenes.push_back(gscene);
  model.defaultScene = 0;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&model, path, /*embedImages=*/true, /*embedBuffers=*/true,
                                   /*prettyPrint=*/false, /*writeBinary=*/true))
    throw std::runtime_error(path + ": cannot write the GLB file");
}

}  // namespace engine
