// `dip body --obj out.obj [--markers markers.obj] [--voxel M]`: builds the mannequin's
// rest mesh, writes it standing on the floor of our z-up world facing +y (world =
// (-x, z, y) of the body frame, soles at z = 0), and prints its size and build time.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "app/cli/command_registry.h"
#include "dip/body/body_markers.h"
#include "dip/body/mannequin_mesh.h"
#include "dip/body/skeleton.h"

namespace dipcli {
namespace {

using Vec = std::array<float, 3>;

// Body frame -> the upright world frame (directions), and points standing on z = 0.
Vec Rotate(const Vec& p) {
  const auto r = dip::BodyToWorldUpright();
  Vec w{};
  for (int i = 0; i < 3; ++i) w[i] = r[3 * i] * p[0] + r[3 * i + 1] * p[1] + r[3 * i + 2] * p[2];
  return w;
}
Vec ToWorld(const Vec& p) {
  Vec w = Rotate(p);
  w[2] += dip::RestPelvisHeight();
  return w;
}

// Writes through `path`.tmp and renames, so a reader never sees half a file.
void WriteAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ": cannot open for writing");
    out << text;
    out.close();
    if (!out) throw std::runtime_error(tmp + ": write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot rename " + tmp + " into place");
  }
}

std::string MeshObj(const dip::MannequinMesh& m) {
  std::vector<Vec> normals(m.vertices.size(), Vec{0, 0, 0});
  for (const auto& t : m.triangles) {
    const Vec& a = m.vertices[static_cast<size_t>(t[0])];
    const Vec& b = m.vertices[static_cast<size_t>(t[1])];
    const Vec& c = m.vertices[static_cast<size_t>(t[2])];
    const Vec u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const Vec n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    for (int i : t)
      for (int k = 0; k < 3; ++k) normals[static_cast<size_t>(i)][k] += n[k];
  }
  std::string s = "# DIP Studio mannequin, rest pose, z-up world facing +y, metres\n";
  char line[128];
  for (const auto& p : m.vertices) {
    const Vec w = ToWorld(p);
    std::snprintf(line, sizeof(line), "v %.6f %.6f %.6f\n", w[0], w[1], w[2]);
    s += line;
  }
  for (const auto& n : normals) {
    const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    const Vec w = Rotate(len > 0 ? Vec{n[0] / len, n[1] / len, n[2] / len} : Vec{0, 1, 0});
    std::snprintf(line, sizeof(line), "vn %.5f %.5f %.5f\n", w[0], w[1], w[2]);
    s += line;
  }
  for (const auto& t : m.triangles) {
    std::snprintf(line, sizeof(line), "f %d//%d %d//%d %d//%d\n", t[0] + 1, t[0] + 1, t[1] + 1,
                  t[1] + 1, t[2] + 1, t[2] + 1);
    s += line;
  }
  return s;
}

// Each marker as a small octahedron (1 cm), one named object per marker.
std::string MarkersObj(const dip::MannequinMesh& m, const std::vector<dip::BodyMarker>& markers) {
  constexpr float kR = 0.01f;
  std::string s = "# DIP Studio mannequin markers (SSM2-style, 67), z-up world, metres\n";
  char line[160];
  int base = 1;
  for (const auto& mk : markers) {
    const Vec c = ToWorld(m.vertices[static_cast<size_t>(mk.vertex)]);
    std::snprintf(line, sizeof(line), "o %s\n# vertex %d\n", mk.name.c_str(), mk.vertex);
    s += line;
    const float d[6][3] = {{kR, 0, 0}, {-kR, 0, 0}, {0, kR, 0},
                           {0, -kR, 0}, {0, 0, kR},  {0, 0, -kR}};
    for (const auto& o : d) {
      std::snprintf(line, sizeof(line), "v %.6f %.6f %.6f\n", c[0] + o[0], c[1] + o[1],
                    c[2] + o[2]);
      s += line;
    }
    // faces of the octahedron, counter-clockwise seen from outside
    const int f[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                         {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    for (const auto& t : f) {
      std::snprintf(line, sizeof(line), "f %d %d %d\n", base + t[0], base + t[1], base + t[2]);
      s += line;
    }
    base += 6;
  }
  return s;
}

const CommandRegistrar kBody(
    "body", "Write the mannequin body mesh (and its 67 markers) as OBJ",
    [](CLI::App& sub) -> std::function<int()> {
      auto obj = std::make_shared<std::string>();
      auto markers_out = std::make_shared<std::string>();
      auto params = std::make_shared<dip::MannequinParams>();
      sub.add_option("--obj", *obj, "Output OBJ of the rest mesh (z-up world)")->required();
      sub.add_option("--markers", *markers_out, "Output OBJ with one octahedron per marker");
      sub.add_option("--voxel", params->voxel_size, "Grid spacing of the body's distance field, m")
          ->check(CLI::Range(0.005, 0.05));
      return [obj, markers_out, params]() -> int {
        const auto t0 = std::chrono::steady_clock::now();
        const dip::MannequinMesh mesh = dip::BuildMannequinMesh(*params);
        const auto t1 = std::chrono::steady_clock::now();
        const auto markers = dip::MannequinMarkers(mesh);
        const auto feet = dip::FootContactVertices(mesh);
        const auto t2 = std::chrono::steady_clock::now();
        WriteAtomically(*obj, MeshObj(mesh));
        if (!markers_out->empty()) WriteAtomically(*markers_out, MarkersObj(mesh, markers));
        const auto lo = dip::BoundsMin(mesh), hi = dip::BoundsMax(mesh);
        const auto ms = [](auto a, auto b) {
          return std::chrono::duration<double, std::milli>(b - a).count();
        };
        std::printf("vertices   %zu\ntriangles  %zu\n", mesh.vertices.size(),
                    mesh.triangles.size());
        std::printf("height     %.3f m (soles at %.4f m below the pelvis)\n", hi[1] - lo[1],
                    -lo[1]);
        std::printf("volume     %.4f m^3\n", dip::SignedVolume(mesh));
        std::printf("markers    %zu; foot contacts L heel/ball/toe %zu/%zu/%zu\n", markers.size(),
                    feet[0].heel.size(), feet[0].ball.size(), feet[0].toe.size());
        std::printf("build      %.1f ms (markers and contacts %.1f ms)\n", ms(t0, t1), ms(t1, t2));
        std::printf("wrote      %s%s%s\n", obj->c_str(), markers_out->empty() ? "" : ", ",
                    markers_out->c_str());
        return 0;
      };
    });

}  // namespace
}  // namespace dipcli
