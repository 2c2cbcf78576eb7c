#include "dip/body/body_markers.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

#include "dip/body/skeleton.h"

namespace dip {
namespace {

using Vec = std::array<float, 3>;

Vec Add(const Vec& a, const Vec& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec Sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec Scale(const Vec& a, float s) { return {a[0] * s, a[1] * s, a[2] * s}; }
float Dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec Cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
float Dist2(const Vec& a, const Vec& b) {
  const Vec d = Sub(a, b);
  return Dot(d, d);
}

// A marker rule: the anchor lerp(joint a, joint b, t) + offset lies inside the body; the
// marker is where the ray from it along `dir` leaves the surface. Left side or midline.
struct MarkerRule {
  const char* name;  // without the L/R prefix for pairs
  bool pair;
  int a, b;
  float t;
  Vec offset, dir;
};

constexpr float kNone = 0.0f;
// clang-format off
const MarkerRule kRules[] = {
    // midline
    {"C7",      false, kNeck,   kNeck,   kNone, {0, -0.01f, 0},  {0, 0.2f, -1}},
    {"CLAV",    false, kNeck,   kNeck,   kNone, {0, -0.04f, 0},  {0, 0, 1}},
    {"STRN",    false, kSpine3, kSpine3, kNone, {0, -0.03f, 0},  {0, 0, 1}},
    {"T8",      false, kSpine3, kSpine3, kNone, {0, 0, 0},       {0, 0, -1}},
    {"MBLLY",   false, kPelvis, kPelvis, kNone, {0, 0.07f, 0},   {0, 0, 1}},
    // head
    {"FHD",     true, kHead, kHead, kNone, {0, 0.09f, 0},    {0.45f, 0.2f, 1}},
    {"BHD",     true, kHead, kHead, kNone, {0, 0.09f, 0},    {0.45f, 0.1f, -1}},
    {"CHEECK",  true, kHead, kHead, kNone, {0, 0.03f, 0.03f}, {0.7f, 0, 1}},
    // trunk
    {"BUST",    true, kSpine3, kSpine3, kNone, {0.085f, 0.02f, 0}, {0, 0, 1}},
    {"BAK",     true, kSpine2, kSpine2, kNone, {0.07f, 0.04f, 0},  {0, 0, -1}},
    {"NWST",    true, kSpine1, kSpine1, kNone, {0, 0, 0.02f},      {1, 0, 0}},
    {"FWT",     true, kPelvis, kPelvis, kNone, {0.09f, 0, 0},      {0.25f, 0, 1}},
    {"BWT",     true, kPelvis, kPelvis, kNone, {0.045f, 0.02f, 0}, {0, 0, -1}},
    {"BUM",     true, kLeftHip, kLeftHip, kNone, {-0.02f, -0.03f, 0}, {0.1f, -0.2f, -1}},
    // arm
    {"SHO",     true, kLeftShoulder, kLeftShoulder, kNone, {-0.01f, 0, 0}, {0, 1, 0}},
    {"BSH",     true, kLeftCollar, kLeftShoulder, 0.4f, {0, -0.01f, 0}, {0, 0.4f, -1}},
    {"BCEP",    true, kLeftShoulder, kLeftElbow, 0.5f, {0, 0, 0}, {0, 0, 1}},
    {"ELB",     true, kLeftElbow, kLeftElbow, kNone, {0, 0, 0}, {0, 0.6f, -1}},
    {"ELBIN",   true, kLeftElbow, kLeftElbow, kNone, {0, 0, 0}, {0, -1, 0.3f}},
    {"FRM2",    true, kLeftElbow, kLeftWrist, 0.5f, {0, 0, 0}, {0, 1, -0.3f}},
    {"IWR",     true, kLeftWrist, kLeftWrist, kNone, {0, 0, 0}, {0, 0, 1}},
    {"OWR",     true, kLeftWrist, kLeftWrist, kNone, {0, 0, 0}, {0, 0, -1}},
    {"FIN",     true, kLeftWrist, kLeftWrist, kNone, {0.13f, -0.004f, 0}, {0, 1, 0}},
    {"THMB",    true, kLeftWrist, kLeftWrist, kNone, {0.06f, -0.011f, 0.055f}, {0.6f, 0, 0.8f}},
    // leg
    {"THI",     true, kLeftHip, kLeftKnee, 0.35f, {0, 0, 0}, {1, 0, 0}},
    {"FTHI",    true, kLeftHip, kLeftKnee, 0.55f, {0, 0, 0}, {0, 0, 1}},
    {"FTHIIN",  true, kLeftHip, kLeftKnee, 0.4f, {0, 0, 0}, {-0.7f, 0, 0.7f}},
    {"KNE",     true, kLeftKnee, kLeftKnee, kNone, {0, 0, 0}, {1, 0, 0}},
    {"KNI",     true, kLeftKnee, kLeftKnee, kNone, {0, 0, 0}, {-1, 0, 0}},
    {"TIB",     true, kLeftKnee, kLeftAnkle, 0.4f, {0, 0, 0}, {0, 0, 1}},
    {"ANK",     true, kLeftAnkle, kLeftAnkle, kNone, {0, 0, 0}, {1, 0, 0}},
    {"HEE",     true, kLeftAnkle, kLeftAnkle, kNone, {0, -0.04f, -0.02f}, {0, -0.2f, -1}},
    {"RSTBEEF", true, kLeftAnkle, kLeftFoot, 0.5f, {0, 0, 0}, {0, 1, 0.2f}},
    {"MT1",     true, kLeftFoot, kLeftFoot, kNone, {0, 0, 0}, {-1, 0, 0}},
    {"MT5",     true, kLeftAnkle, kLeftFoot, 0.65f, {0, 0, 0}, {1, 0, 0}},
    {"TOE",     true, kLeftFoot, kLeftFoot, kNone, {0, 0, 0.04f}, {0, 0.5f, 1}},
};
// clang-format on

Vec JointPos(int j) { return RestPosition(j); }

Vec Anchor(const MarkerRule& r) {
  const Vec a = JointPos(r.a), b = JointPos(r.b);
  return Add(Add(a, Scale(Sub(b, a), r.t)), r.offset);
}

// The first point where the ray o + s d (s > 0) leaves the mesh (crosses a triangle
// whose outward normal faces along d); false if there is none.
bool RayExit(const MannequinMesh& mesh, const Vec& o, const Vec& d, Vec& hit) {
  float best = 1e30f;
  for (const auto& t : mesh.triangles) {
    const Vec& p0 = mesh.vertices[static_cast<size_t>(t[0])];
    const Vec e1 = Sub(mesh.vertices[static_cast<size_t>(t[1])], p0);
    const Vec e2 = Sub(mesh.vertices[static_cast<size_t>(t[2])], p0);
    if (Dot(Cross(e1, e2), d) <= 0.0f) continue;  // entering or parallel
    const Vec pv = Cross(d, e2);
    const float det = Dot(e1, pv);
    if (std::fabs(det) < 1e-14f) continue;
    const float inv = 1.0f / det;
    const Vec tv = Sub(o, p0);
    const float u = Dot(tv, pv) * inv;
    if (u < 0.0f || u > 1.0f) continue;
    const Vec qv = Cross(tv, e1);
    const float v = Dot(d, qv) * inv;
    if (v < 0.0f || u + v > 1.0f) continue;
    const float s = Dot(e2, qv) * inv;
    if (s > 0.0f && s < best) best = s;
  }
  if (best >= 1e30f) return false;
  hit = Add(o, Scale(d, best));
  return true;
}

int NearestVertex(const MannequinMesh& mesh, const Vec& p, bool midline_only,
                  const std::vector<int>& mirror) {
  int best = -1;
  float best_d = 1e30f;
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (midline_only && mirror[v] != static_cast<int>(v)) continue;
    const float d = Dist2(mesh.vertices[v], p);
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(v);
    }
  }
  return best;
}

}  // namespace

std::vector<int> MirrorVertexMap(const MannequinMesh& mesh) {
  const size_t n = mesh.vertices.size();
  if (mesh.mirror.size() == n) {
    for (size_t v = 0; v < n; ++v) {
      const int m = mesh.mirror[v];
      if (m < 0 || static_cast<size_t>(m) >= n ||
          mesh.mirror[static_cast<size_t>(m)] != static_cast<int>(v))
        throw std::runtime_error("mirror map: mesh.mirror is not an involution");
    }
    return mesh.mirror;
  }
  // match quantised positions (0.01 mm), then fall back to the nearest within 0.1 mm
  constexpr float kQuantum = 1e-5f;
  const auto key = [&](const Vec& p) {
    return std::make_tuple(std::lround(p[0] / kQuantum), std::lround(p[1] / kQuantum),
                           std::lround(p[2] / kQuantum));
  };
  std::map<std::tuple<long, long, long>, int> index;
  for (size_t v = 0; v < n; ++v) index.emplace(key(mesh.vertices[v]), static_cast<int>(v));
  std::vector<int> mirror(n, -1);
  for (size_t v = 0; v < n; ++v) {
    const Vec m = {-mesh.vertices[v][0], mesh.vertices[v][1], mesh.vertices[v][2]};
    const auto it = index.find(key(m));
    if (it != index.end()) {
      mirror[v] = it->second;
      continue;
    }
    int best = -1;
    float best_d = 1e-8f;  // (0.1 mm)^2
    for (size_t w = 0; w < n; ++w) {
      const float d = Dist2(mesh.vertices[w], m);
      if (d <= best_d) {
        best_d = d;
        best = static_cast<int>(w);
      }
    }
    if (best < 0)
      throw std::runtime_error("mirror map: vertex " + std::to_string(v) + " has no mirror");
    mirror[v] = best;
  }
  return mirror;
}

std::vector<BodyMarker> MannequinMarkers(const MannequinMesh& mesh) {
  const std::vector<int> mirror = MirrorVertexMap(mesh);
  std::vector<BodyMarker> midline, left, right;
  for (const MarkerRule& r : kRules) {
    Vec d = r.dir;
    d = Scale(d, 1.0f / std::sqrt(Dot(d, d)));
    Vec hit;
    if (!RayExit(mesh, Anchor(r), d, hit))
      throw std::runtime_error(std::string("body markers: the ray of marker ") + r.name +
                               " does not leave the mesh");
    const int v = NearestVertex(mesh, hit, !r.pair, mirror);
    if (v < 0) throw std::runtime_error(std::string("body markers: no vertex for ") + r.name);
    if (!r.pair) {
      midline.push_back({r.name, v});
    } else {
      left.push_back({std::string("L") + r.name, v});
      right.push_back({std::string("R") + r.name, mirror[static_cast<size_t>(v)]});
    }
  }
  std::vector<BodyMarker> out = midline;
  for (size_t i = 0; i < left.size(); ++i) {
    out.push_back(left[i]);
    out.push_back(right[i]);
  }
  return out;
}

std::vector<int> MarkerMirror(const std::vector<BodyMarker>& markers) {
  std::map<std::string, int> by_name;
  for (size_t i = 0; i < markers.size(); ++i) by_name[markers[i].name] = static_cast<int>(i);
  std::vector<int> out(markers.size());
  for (size_t i = 0; i < markers.size(); ++i) {
    std::string name = markers[i].name;
    const bool paired = name.size() > 1 && (name[0] == 'L' || name[0] == 'R') &&
                        by_name.count((name[0] == 'L' ? "R" : "L") + name.substr(1));
    if (paired) name[0] = name[0] == 'L' ? 'R' : 'L';
    out[i] = by_name.at(name);
  }
  return out;
}

std::array<FootContacts, 2> FootContactVertices(const MannequinMesh& mesh) {
  constexpr float kSoleBand = 0.015f;  // height above the floor counted as sole
  constexpr float kRadius = 0.04f;     // horizontal reach of each contact point
  const float sole = -RestPelvisHeight();
  std::array<FootContacts, 2> out;
  for (int side = 0; side < 2; ++side) {
    const int ankle = side == 0 ? kLeftAnkle : kRightAnkle;
    const int foot = side == 0 ? kLeftFoot : kRightFoot;
    const Vec pa = JointPos(ankle), pf = JointPos(foot);
    const std::array<Vec, 3> centre = {Vec{pa[0], sole, pa[2] - 0.035f}, Vec{pf[0], sole, pf[2]},
                                       Vec{pf[0], sole, pf[2] + 0.05f}};
    std::array<std::vector<int>*, 3> group = {&out[side].heel, &out[side].ball, &out[side].toe};
    for (size_t v = 0; v < mesh.vertices.size(); ++v) {
      const Vec& p = mesh.vertices[v];
      if (p[1] > sole + kSoleBand || (side == 0) != (p[0] > 0.0f)) continue;
      int best = -1;
      float best_d = kRadius * kRadius;
      for (int c = 0; c < 3; ++c) {
        const float dx = p[0] - centre[static_cast<size_t>(c)][0];
        const float dz = p[2] - centre[static_cast<size_t>(c)][2];
        if (dx * dx + dz * dz < best_d) {
          best_d = dx * dx + dz * dz;
          best = c;
        }
      }
      if (best >= 0) group[static_cast<size_t>(best)]->push_back(static_cast<int>(v));
    }
    for (auto* g : group)
      if (g->empty())
        throw std::runtime_error("foot contacts: a contact group of the " +
                                 std::string(side == 0 ? "left" : "right") + " foot is empty");
  }
  return out;
}

}  // namespace dip
