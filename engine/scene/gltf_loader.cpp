#include "engine/scene/gltf_loader.h"

#include <tiny_gltf.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>

namespace engine {
namespace {

// Column-major 4x4 affine transform, doubles (glTF's convention).
using Mat4 = std::array<double, 16>;

constexpr Mat4 kIdentity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
constexpr int kMaxDepth = 256;  // node nesting guard against cyclic files

Mat4 Mul(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[k * 4 + row] * b[c * 4 + k];
      r[c * 4 + row] = s;
    }
  return r;
}

double Det3(const Mat4& m) {
  return m[0] * (m[5] * m[10] - m[9] * m[6]) - m[4] * (m[1] * m[10] - m[9] * m[2]) +
         m[8] * (m[1] * m[6] - m[5] * m[2]);
}

Vec3 Apply(const Mat4& m, double x, double y, double z) {
  return {static_cast<float>(m[0] * x + m[4] * y + m[8] * z + m[12]),
          static_cast<float>(m[1] * x + m[5] * y + m[9] * z + m[13]),
          static_cast<float>(m[2] * x + m[6] * y + m[10] * z + m[14])};
}

[[noreturn]] void Fail(const std::string& path, const std::string& why) {
  throw std::runtime_error(path + ": " + why);
}

Mat4 LocalTransform(const tinygltf::Node& node, const std::string& path) {
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16) Fail(path, "node '" + node.name + "' has a bad matrix");
    Mat4 m;
    for (int i = 0; i < 16; ++i) m[i] = node.matrix[i];
    return m;
  }
  Mat4 t = kIdentity, r = kIdentity, s = kIdentity;
  if (!node.translation.empty()) {
    if (node.translation.size() != 3) Fail(path, "node '" + node.name + "' has a bad translation");
    t[12] = node.translation[0];
    t[13] = node.translation[1];
    t[14] = node.translation[2];
  }
  if (!node.rotation.empty()) {
    if (node.rotation.size() != 4) Fail(path, "node '" + node.name + "' has a bad rotation");
    double x = node.rotation[0], y = node.rotation[1], z = node.rotation[2], w = node.rotation[3];
    const double n = std::sqrt(x * x + y * y + z * z + w * w);
    if (!(n > 0)) Fail(path, "node '" + node.name + "' has a zero rotation quaternion");
    x /= n; y /= n; z /= n; w /= n;
    r = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),     0,
         2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),     0,
         2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y), 0,
         0, 0, 0, 1};
  }
  if (!node.scale.empty()) {
    if (node.scale.size() != 3) Fail(path, "node '" + node.name + "' has a bad scale");
    s[0] = node.scale[0];
    s[5] = node.scale[1];
    s[10] = node.scale[2];
  }
  return Mul(t, Mul(r, s));
}

// The bytes of accessor `index`, checked against its buffer view and buffer.
struct AccessorView {
  const unsigned char* data = nullptr;
  size_t count = 0;
  size_t stride = 0;
  int component_type = 0;
  int components = 0;
  bool normalized = false;
};

AccessorView View(const tinygltf::Model& model, int index, const std::string& path,
                  const std::string& what) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size()))
    Fail(path, what + ": accessor " + std::to_string(index) + " does not exist");
  const auto& acc = model.accessors[index];
  if (acc.sparse.isSparse) Fail(path, what + ": sparse accessors are not supported");
  if (acc.bufferView < 0 || acc.bufferView >= static_cast<int>(model.bufferViews.size()))
    Fail(path, what + ": accessor " + std::to_string(index) + " has no valid buffer view");
  const auto& bv = model.bufferViews[acc.bufferView];
  if (bv.buffer < 0 || bv.buffer >= static_cast<int>(model.buffers.size()))
    Fail(path, what + ": buffer view " + std::to_string(acc.bufferView) + " has no valid buffer");
  const auto& buf = model.buffers[bv.buffer];
  const int comp_size = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(acc.componentType));
  const int comps = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(acc.type));
  const int stride = acc.ByteStride(bv);
  if (comp_size <= 0 || comps <= 0 || stride <= 0)
    Fail(path, what + ": accessor " + std::to_string(index) + " has a bad type or stride");
  const size_t elem = static_cast<size_t>(comp_size) * comps;
  if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset)
    Fail(path, what + ": buffer view " + std::to_string(acc.bufferView) + " overruns its buffer");
  if (acc.count > 0) {
    const size_t limit = bv.byteLength;
    const bool fits = acc.byteOffset <= limit && elem <= limit - acc.byteOffset &&
                      (acc.count - 1) <= (limit - acc.byteOffset - elem) / static_cast<size_t>(stride);
    if (!fits) Fail(path, what + ": accessor " + std::to_string(index) + " overruns its buffer view");
  }
  AccessorView v;
  v.data = buf.data.data() + bv.byteOffset + acc.byteOffset;
  v.count = acc.count;
  v.stride = static_cast<size_t>(stride);
  v.component_type = acc.componentType;
  v.components = comps;
  v.normalized = acc.normalized;
  return v;
}

double ReadComponent(const AccessorView& v, size_t i, int c) {
  const unsigned char* p = v.data + i * v.stride;
  switch (v.component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p + 4 * c, 4); return f; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      const double x = p[c];
      return v.normalized ? x / 255.0 : x;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t s; std::memcpy(&s, p + 2 * c, 2);
      return v.normalized ? s / 65535.0 : s;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t u; std::memcpy(&u, p + 4 * c, 4); return u; }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t b; std::memcpy(&b, p + c, 1);
      return v.normalized ? std::max(b / 127.0, -1.0) : b;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t s; std::memcpy(&s, p + 2 * c, 2);
      return v.normalized ? std::max(s / 32767.0, -1.0) : s;
    }
    default: return 0;
  }
}

// Image callback that ignores textures: geometry and base colours are all we read.
bool SkipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int,
               const unsigned char*, int, void*) {
  return true;
}

struct Builder {
  const tinygltf::Model& model;
  const std::string& path;

  void AddPrimitive(const tinygltf::Primitive& prim, const Mat4& m, SceneObject& obj,
                    const std::string& where) {
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN)
      return;  // points and lines have no surface
    if (prim.extensions.count("KHR_draco_mesh_compression") || prim.extensions.count("EXT_meshopt_compression"))
      Fail(path, where + ": compressed meshes (Draco, meshopt) are not supported; export uncompressed");
    auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) Fail(path, where + ": primitive without POSITION");
    const AccessorView pos = View(model, pos_it->second, path, where + " POSITION");
    if (pos.components != 3 || pos.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT)
      Fail(path, where + ": POSITION must be float VEC3 (quantized meshes are not supported)");

    Vec3 color{0.8f, 0.8f, 0.8f};
    if (prim.material >= 0) {
      if (prim.material >= static_cast<int>(model.materials.size()))
        Fail(path, where + ": material " + std::to_string(prim.material) + " does not exist");
      const auto& f = model.materials[prim.material].pbrMetallicRoughness.baseColorFactor;
      if (f.size() >= 3) color = {static_cast<float>(f[0]), static_cast<float>(f[1]),
                                  static_cast<float>(f[2])};
    }
    if (obj.mesh.vertices.empty()) obj.base_color = color;

    const uint32_t base = static_cast<uint32_t>(obj.mesh.vertices.size());
    if (pos.count > kMaxSceneTriangles * 3)
      Fail(path, where + ": too many vertices (" + std::to_string(pos.count) + ")");
    for (size_t i = 0; i < pos.count; ++i)
      obj.mesh.vertices.push_back(
          Apply(m, ReadComponent(pos, i, 0), ReadComponent(pos, i, 1), ReadComponent(pos, i, 2)));

    // Per-vertex colours: COLOR_0 when present, else the material's base colour.
    auto col_it = prim.attributes.find("COLOR_0");
    if (col_it != prim.attributes.end()) {
      const AccessorView col = View(model, col_it->second, path, where + " COLOR_0");
      if (col.count != pos.count || col.components < 3)
        Fail(path, where + ": COLOR_0 does not match POSITION");
      for (size_t i = 0; i < col.count; ++i)
        obj.mesh.colors.push_back({static_cast<float>(ReadComponent(col, i, 0) * color.x),
                                   static_cast<float>(ReadComponent(col, i, 1) * color.y),
                                   static_cast<float>(ReadComponent(col, i, 2) * color.z)});
    } else {
      obj.mesh.colors.insert(obj.mesh.colors.end(), pos.count, color);
    }

    std::vector<uint32_t> idx;
    if (prim.indices >= 0) {
      const AccessorView iv = View(model, prim.indices, path, where + " indices");
      if (iv.components != 1 || (iv.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                                  iv.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                                  iv.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
        Fail(path, where + ": indices must be unsigned scalars");
      idx.reserve(iv.count);
      for (size_t i = 0; i < iv.count; ++i) {
        const double k = ReadComponent(iv, i, 0);
        if (k >= static_cast<double>(pos.count))
          Fail(path, where + ": index " + std::to_string(static_cast<uint64_t>(k)) +
                         " is out of range (" + std::to_string(pos.count) + " vertices)");
        idx.push_back(static_cast<uint32_t>(k));
      }
    } else {
      idx.resize(pos.count);
      for (size_t i = 0; i < pos.count; ++i) idx[i] = static_cast<uint32_t>(i);
    }
    // A mirroring transform flips the winding: swap two corners to keep it outward.
    const bool flip = Det3(m) < 0;
    auto emit = [&](uint32_t a, uint32_t b, uint32_t c) {
      if (flip) std::swap(b, c);
      obj.mesh.triangles.push_back({base + a, base + b, base + c});
    };
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (idx.size() % 3 != 0) Fail(path, where + ": index count is not a multiple of 3");
      for (size_t i = 0; i + 2 < idx.size(); i += 3) emit(idx[i], idx[i + 1], idx[i + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (size_t i = 0; i + 2 < idx.size(); ++i)
        (i % 2 == 0) ? emit(idx[i], idx[i + 1], idx[i + 2]) : emit(idx[i + 1], idx[i], idx[i + 2]);
    } else {
      for (size_t i = 1; i + 1 < idx.size(); ++i) emit(idx[0], idx[i], idx[i + 1]);
    }
  }

  void AddSubtree(int node_index, const Mat4& parent, SceneObject& obj, int depth) {
    if (depth > kMaxDepth) Fail(path, "the node hierarchy is too deep or cyclic");
    if (node_index < 0 || node_index >= static_cast<int>(model.nodes.size()))
      Fail(path, "node " + std::to_string(node_index) + " does not exist");
    const auto& node = model.nodes[node_index];
    const Mat4 m = Mul(parent, LocalTransform(node, path));
    if (node.mesh >= 0) {
      if (node.mesh >= static_cast<int>(model.meshes.size()))
        Fail(path, "node '" + node.name + "' uses mesh " + std::to_string(node.mesh) +
                       " which does not exist");
      const auto& mesh = model.meshes[node.mesh];
      for (size_t p = 0; p < mesh.primitives.size(); ++p)
        AddPrimitive(mesh.primitives[p], m, obj,
                     "mesh '" + mesh.name + "' primitive " + std::to_string(p));
    }
    for (int child : node.children) AddSubtree(child, m, obj, depth + 1);
  }
};

std::string ObjectName(const tinygltf::Model& model, int node_index) {
  const auto& node = model.nodes[node_index];
  if (!node.name.empty()) return node.name;
  if (node.mesh >= 0 && node.mesh < static_cast<int>(model.meshes.size()) &&
      !model.meshes[node.mesh].name.empty())
    return model.meshes[node.mesh].name;
  return "node_" + std::to_string(node_index);
}

}  // namespace

Scene LoadGltf(const std::string& path) {
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw std::runtime_error(path + ": cannot open the file");
  char magic[4] = {0, 0, 0, 0};
  probe.read(magic, 4);
  const bool binary = probe.gcount() == 4 && std::memcmp(magic, "glTF", 4) == 0;
  probe.close();

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(SkipImage, nullptr);
  std::string err, warn;
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                         : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw std::runtime_error(path + ": not a valid glTF file" + (err.empty() ? "" : ": " + err));
  }

  // Roots: the default scene's nodes, or every node without a parent.
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int s = model.defaultScene >= 0 && model.defaultScene < static_cast<int>(model.scenes.size())
                      ? model.defaultScene : 0;
    roots = model.scenes[s].nodes;
  } else {
    std::set<int> children;
    for (const auto& n : model.nodes) children.insert(n.children.begin(), n.children.end());
    for (int i = 0; i < static_cast<int>(model.nodes.size()); ++i)
      if (!children.count(i)) roots.push_back(i);
  }
  for (int r : roots)
    if (r < 0 || r >= static_cast<int>(model.nodes.size()))
      Fail(path, "scene node " + std::to_string(r) + " does not exist");

  // Descend through single wrapper nodes ("RootNode", "Scene") to the real objects.
  Mat4 wrapper = kIdentity;
  for (int depth = 0; roots.size() == 1 && depth < kMaxDepth; ++depth) {
    const auto& n = model.nodes[roots[0]];
    if (n.mesh >= 0 || n.children.empty()) break;
    wrapper = Mul(wrapper, LocalTransform(n, path));
    roots = n.children;
    for (int r : roots)
      if (r < 0 || r >= static_cast<int>(model.nodes.size()))
        Fail(path, "node " + std::to_string(r) + " does not exist");
  }

  Scene scene;
  scene.source = path;
  Builder builder{model, path};
  std::map<std::string, int> name_count;
  for (int r : roots) {
    SceneObject obj;
    obj.name = ObjectName(model, r);
    if (int k = ++name_count[obj.name]; k > 1) obj.name += "_" + std::to_string(k);
    builder.AddSubtree(r, wrapper, obj, 0);
    if (obj.mesh.triangles.empty()) continue;  // cameras, lights, empty groups
    SetCategory(obj, GuessCategory(obj.name));
    scene.objects.push_back(std::move(obj));
  }
  if (scene.objects.empty()) Fail(path, "the file has no triangle meshes");
  return scene;
}

}  // namespace engine
