#include "engine/scene/ply_loader.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace engine {
namespace {

enum class Format { kAscii, kLittle, kBig };
enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct Property {
  std::string name;
  Type type = Type::kFloat32;
  bool is_list = false;
  Type count_type = Type::kUint8;
};

struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> properties;
};

constexpr size_t kMaxElements = 200000000;  // refuse absurd headers before allocating

bool ParseType(const std::string& s, Type& t) {
  static const std::pair<const char*, Type> kTypes[] = {
      {"char", Type::kInt8},     {"int8", Type::kInt8},     {"uchar", Type::kUint8},
      {"uint8", Type::kUint8},   {"short", Type::kInt16},   {"int16", Type::kInt16},
      {"ushort", Type::kUint16}, {"uint16", Type::kUint16}, {"int", Type::kInt32},
      {"int32", Type::kInt32},   {"uint", Type::kUint32},   {"uint32", Type::kUint32},
      {"float", Type::kFloat32}, {"float32", Type::kFloat32}, {"double", Type::kFloat64},
      {"float64", Type::kFloat64}};
  for (const auto& [n, ty] : kTypes)
    if (s == n) { t = ty; return true; }
  return false;
}

size_t TypeSize(Type t) {
  switch (t) {
    case Type::kInt8: case Type::kUint8: return 1;
    case Type::kInt16: case Type::kUint16: return 2;
    case Type::kInt32: case Type::kUint32: case Type::kFloat32: return 4;
    case Type::kFloat64: return 8;
  }
  return 1;
}

class Reader {
 public:
  Reader(std::istream& in, Format format, const std::string& path)
      : in_(in), format_(format), path_(path) {}

  double Read(Type t) {
    if (format_ == Format::kAscii) return ReadAscii();
    unsigned char b[8];
    const size_t n = TypeSize(t);
    in_.read(reinterpret_cast<char*>(b), static_cast<std::streamsize>(n));
    if (in_.gcount() != static_cast<std::streamsize>(n))
      throw std::runtime_error(path_ + ": unexpected end of the binary data");
    if (format_ == Format::kBig) std::reverse(b, b + n);
    switch (t) {
      case Type::kInt8: { int8_t v; std::memcpy(&v, b, 1); return v; }
      case Type::kUint8: return b[0];
      case Type::kInt16: { int16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::kUint16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::kInt32: { int32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::kUint32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::kFloat32: { float v; std::memcpy(&v, b, 4); return v; }
      case Type::kFloat64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }

  // Ascii data: one element per line; `line_` counts lines for error messages.
  void BeginElement() {
    if (format_ != Format::kAscii) return;
    std::string line;
    do {
      if (!std::getline(in_, line))
        throw std::runtime_error(path_ + ":" + std::to_string(line_) + ": unexpected end of file");
      ++line_;
    } while (line.find_first_not_of(" \t\r") == std::string::npos);
    fields_.clear();
    fields_.str(line);
  }
  void SetLine(size_t line) { line_ = line; }

 private:
  double ReadAscii() {
    std::string tok;
    if (!(fields_ >> tok))
      throw std::runtime_error(path_ + ":" + std::to_string(line_) + ": too few values");
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0')
      throw std::runtime_error(path_ + ":" + std::to_string(line_) + ": '" + tok +
                               "' is not a number");
    return v;
  }

  std::istream& in_;
  Format format_;
  const std::string& path_;
  std::istringstream fields_;
  size_t line_ = 0;
};

}  // namespace

Scene LoadPly(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the file");
  std::string line;
  size_t line_no = 0;
  auto next_line = [&]() -> bool {
    if (!std::getline(in, line)) return false;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next_line() || line != "ply") throw std::runtime_error(path + ": not a PLY file");
  Format format = Format::kAscii;
  bool have_format = false;
  std::vector<Element> elements;
  for (;;) {
    if (!next_line())
      throw std::runtime_error(path + ": the header has no end_header line");
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    auto bad = [&](const std::string& why) {
      return std::runtime_error(path + ":" + std::to_string(line_no) + ": " + why);
    };
    if (key == "end_header") break;
    if (key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      std::string f;
      ls >> f;
      if (f == "ascii") format = Format::kAscii;
      else if (f == "binary_little_endian") format = Format::kLittle;
      else if (f == "binary_big_endian") format = Format::kBig;
      else throw bad("unknown format '" + f + "'");
      have_format = true;
    } else if (key == "element") {
      Element e;
      long long count = -1;
      ls >> e.name >> count;
      if (e.name.empty() || count < 0 || static_cast<unsigned long long>(count) > kMaxElements)
        throw bad("bad element line");
      e.count = static_cast<size_t>(count);
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) throw bad("property before any element");
      Property p;
      std::string t;
      ls >> t;
      if (t == "list") {
        std::string ct, vt;
        ls >> ct >> vt >> p.name;
        p.is_list = true;
        if (!ParseType(ct, p.count_type) || !ParseType(vt, p.type)) throw bad("bad list property");
      } else {
        ls >> p.name;
        if (!ParseType(t, p.type)) throw bad("unknown property type '" + t + "'");
      }
      if (p.name.empty()) throw bad("property without a name");
      elements.back().properties.push_back(p);
    } else {
      throw bad("unexpected header line '" + line + "'");
    }
  }
  if (!have_format) throw std::runtime_error(path + ": the header has no format line");

  SceneObject obj;
  obj.name = std::filesystem::path(path).stem().string();
  Reader reader(in, format, path);
  reader.SetLine(line_no);
  bool have_vertices = false;
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    int ix = -1, iy = -1, iz = -1, ir = -1, ig = -1, ib = -1, iface = -1;
    for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
      const auto& n = e.properties[k].name;
      if (n == "x") ix = k; else if (n == "y") iy = k; else if (n == "z") iz = k;
      else if (n == "red" || n == "r") ir = k; else if (n == "green" || n == "g") ig = k;
      else if (n == "blue" || n == "b") ib = k;
      else if ((n == "vertex_indices" || n == "vertex_index") && e.properties[k].is_list) iface = k;
    }
    if (is_vertex && (ix < 0 || iy < 0 || iz < 0))
      throw std::runtime_error(path + ": the vertex element has no x, y, z properties");
    if (is_face && iface < 0)
      throw std::runtime_error(path + ": the face element has no vertex_indices list");
    const bool colors = is_vertex && ir >= 0 && ig >= 0 && ib >= 0;
    const float color_scale = colors && e.properties[ir].type == Type::kUint8 ? 1.0f / 255 : 1.0f;
    if (is_vertex) {
      obj.mesh.vertices.reserve(std::min<size_t>(e.count, 50000000));
      have_vertices = true;
    }
    std::vector<double> values(e.properties.size());
    std::vector<uint32_t> poly;
    for (size_t i = 0; i < e.count; ++i) {
      reader.BeginElement();
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        if (!p.is_list) {
          values[k] = reader.Read(p.type);
          continue;
        }
        const double n = reader.Read(p.count_type);
        if (n < 0 || n > 1000)
          throw std::runtime_error(path + ": element '" + e.name + "' " + std::to_string(i) +
                                   " has a list of " + std::to_string(n) + " entries");
        poly.clear();
        for (int j = 0; j < static_cast<int>(n); ++j) {
          const double v = reader.Read(p.type);
          if (static_cast<int>(k) == iface) {
            if (v < 0 || v >= static_cast<double>(obj.mesh.vertices.size()) || !have_vertices)
              throw std::runtime_error(path + ": face " + std::to_string(i) + " uses vertex " +
                                       std::to_string(static_cast<long long>(v)) + " of " +
                                       std::to_string(obj.mesh.vertices.size()));
            poly.push_back(static_cast<uint32_t>(v));
          }
        }
        if (static_cast<int>(k) == iface)
          for (size_t j = 1; j + 1 < poly.size(); ++j)
            obj.mesh.triangles.push_back({poly[0], poly[j], poly[j + 1]});
      }
      if (is_vertex) {
        obj.mesh.vertices.push_back({static_cast<float>(values[ix]), static_cast<float>(values[iy]),
                                     static_cast<float>(values[iz])});
        if (colors)
          obj.mesh.colors.push_back({static_cast<float>(values[ir]) * color_scale,
                                     static_cast<float>(values[ig]) * color_scale,
                                     static_cast<float>(values[ib]) * color_scale});
      }
    }
  }
  if (obj.mesh.triangles.empty())
    throw std::runtime_error(path + ": the file has no faces (point clouds are not supported)");
  if (!obj.mesh.colors.empty()) {
    Vec3 mean{};
    for (const auto& c : obj.mesh.colors) mean += c;
    obj.base_color = mean / static_cast<float>(obj.mesh.colors.size());
  }
  obj.category = GuessCategory(obj.name);
  obj.inside_rule = InsideRule::kFacing;  // scans: oriented, open, one piece
  Scene scene;
  scene.source = path;
  scene.objects.push_back(std::move(obj));
  return scene;
}

}  // namespace engine
