#include "dip/body/mannequin_mesh.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dip/body/skeleton.h"

namespace dip {
namespace {

struct V3 {
  float x = 0, y = 0, z = 0;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(V3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
float Dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
float Length(V3 a) { return std::sqrt(Dot(a, a)); }
V3 Lerp(V3 a, V3 b, float t) { return a + (b - a) * t; }
V3 Joint(int j) {
  const auto p = RestPosition(j);
  return {p[0], p[1], p[2]};
}

// The trunk, from the crotch to the base of the neck: elliptic cross-sections (half width
// a, half depth b, centre depth cz) at a few heights, interpolated with a cubic
// (Catmull-Rom) so that the outline has no waists between parts.
struct TrunkKey {
  float y, a, b, cz;
};
constexpr TrunkKey kTrunkKeys[] = {
    {-0.16f, 0.150f, 0.095f, -0.010f},  // crotch
    {-0.08f, 0.168f, 0.110f, -0.015f},  // greater trochanters (hip width)
    {0.00f, 0.158f, 0.108f, -0.010f},   // iliac crest
    {0.10f, 0.140f, 0.104f, 0.005f},    // waist
    {0.20f, 0.152f, 0.114f, 0.005f},    // lower ribs
    {0.30f, 0.164f, 0.122f, 0.000f},    // chest (depth 0.24)
    {0.38f, 0.158f, 0.115f, -0.012f},   // armpits
    {0.45f, 0.110f, 0.085f, -0.030f},   // base of the neck
};
constexpr int kNumTrunkKeys = static_cast<int>(sizeof(kTrunkKeys) / sizeof(kTrunkKeys[0]));

TrunkKey TrunkProfile(float y) {
  const auto& k = kTrunkKeys;
  y = std::clamp(y, k[0].y, k[kNumTrunkKeys - 1].y);
  int i = 0;
  while (i + 2 < kNumTrunkKeys && y > k[i + 1].y) ++i;
  const auto tangent = [&](int j, float TrunkKey::*f) {
    const int lo = std::max(j - 1, 0), hi = std::min(j + 1, kNumTrunkKeys - 1);
    return (k[hi].*f - k[lo].*f) / (k[hi].y - k[lo].y);
  };
  const float dy = k[i + 1].y - k[i].y, t = (y - k[i].y) / dy;
  const float t2 = t * t, t3 = t2 * t;
  const float h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2;
  const float h11 = t3 - t2;
  const auto interp = [&](float TrunkKey::*f) {
    return h00 * (k[i].*f) + h10 * dy * tangent(i, f) + h01 * (k[i + 1].*f) +
           h11 * dy * tangent(i + 1, f);
  };
  return {y, interp(&TrunkKey::a), interp(&TrunkKey::b), interp(&TrunkKey::cz)};
}

// A body part's solid: a tapered capsule (a -> b, radii ra -> rb), an axis-aligned
// ellipsoid (centre a, radii r), an axis-aligned rounded box (centre a, half size r,
// corner radius ra) or the trunk. Each belongs to the joint that moves it. The trunk is
// one solid for the field; for skinning it is cut into height bands [ra, rb], one per
// spine joint.
enum class Shape { kCapsule, kEllipsoid, kBox, kTrunk };
enum class Use { kBoth, kField, kSkin };
struct Primitive {
  Shape shape;
  int joint;
  V3 a, b, r;
  float ra = 0, rb = 0;
  Use use = Use::kBoth;
};

Primitive Capsule(int joint, V3 a, V3 b, float ra, float rb) {
  return {Shape::kCapsule, joint, a, b, {}, ra, rb};
}
Primitive Ellipsoid(int joint, V3 c, V3 r) { return {Shape::kEllipsoid, joint, c, {}, r, 0, 0}; }
Primitive Box(int joint, V3 c, V3 half, float round) {
  return {Shape::kBox, joint, c, {}, half, round, 0};
}
Primitive TrunkBand(int joint, float y_lo, float y_hi, Use use) {
  return {Shape::kTrunk, joint, {}, {}, {}, y_lo, y_hi, use};
}

float TrunkDistance(V3 p) {
  const TrunkKey c = TrunkProfile(p.y);
  const float qx = p.x / c.a, qz = (p.z - c.cz) / c.b;
  const float k0 = std::sqrt(qx * qx + qz * qz);
  const float k1 = std::sqrt(qx * qx / (c.a * c.a) + qz * qz / (c.b * c.b));
  const float dr = k1 > 1e-12f ? k0 * (k0 - 1.0f) / k1 : -std::min(c.a, c.b);
  const float dy = std::max(kTrunkKeys[0].y - p.y, p.y - kTrunkKeys[kNumTrunkKeys - 1].y);
  if (dr > 0.0f && dy > 0.0f) return std::sqrt(dr * dr + dy * dy);
  return std::max(dr, dy);
}

float PrimitiveDistance(const Primitive& s, V3 p) {
  switch (s.shape) {
    case Shape::kCapsule: {
      // distance to the closest point of the axis minus the interpolated radius
      const V3 ba = s.b - s.a;
      const float t = std::clamp(Dot(p - s.a, ba) / Dot(ba, ba), 0.0f, 1.0f);
      return Length(p - (s.a + ba * t)) - (s.ra + (s.rb - s.ra) * t);
    }
    case Shape::kEllipsoid: {
      // first-order distance to an ellipsoid: k0 (k0 - 1) / k1
      const V3 q = p - s.a;
      const V3 q1 = {q.x / s.r.x, q.y / s.r.y, q.z / s.r.z};
      const V3 q2 = {q1.x / s.r.x, q1.y / s.r.y, q1.z / s.r.z};
      const float k0 = Length(q1), k1 = Length(q2);
      if (k1 < 1e-12f) return -std::min({s.r.x, s.r.y, s.r.z});
      return k0 * (k0 - 1.0f) / k1;
    }
    case Shape::kBox: {
      const V3 q = {std::fabs(p.x - s.a.x) - s.r.x, std::fabs(p.y - s.a.y) - s.r.y,
                    std::fabs(p.z - s.a.z) - s.r.z};
      const V3 out = {std::max(q.x, 0.0f), std::max(q.y, 0.0f), std::max(q.z, 0.0f)};
      return Length(out) + std::min(std::max({q.x, q.y, q.z}), 0.0f) - s.ra;
    }
    case Shape::kTrunk:  // outside its band, the distance to the band is added
      return TrunkDistance(p) + std::max({s.ra - p.y, p.y - s.rb, 0.0f});
  }
  return 1e9f;
}

// Polynomial smooth minimum: equals min(a, b) when |a - b| >= k, at most k/4 below it.
float SmoothMin(float a, float b, float k) {
  if (k <= 0.0f) return std::min(a, b);
  const float h = std::max(k - std::fabs(a - b), 0.0f) / k;
  return std::min(a, b) - h * h * k * 0.25f;
}

// The parts of an average adult, left side and midline, placed on the rest skeleton.
std::vector<Primitive> LeftAndMidline() {
  const V3 hip = Joint(kLeftHip), knee = Joint(kLeftKnee);
  const V3 ankle = Joint(kLeftAnkle), foot = Joint(kLeftFoot), head = Joint(kHead);
  const V3 neck = Joint(kNeck), shoulder = Joint(kLeftShoulder), elbow = Joint(kLeftElbow);
  const V3 wrist = Joint(kLeftWrist);
  return {
      // trunk (midline): one solid for the field, four bands for the skin
      TrunkBand(kPelvis, -1e3f, 1e3f, Use::kField),
      TrunkBand(kPelvis, -1e3f, 0.07f, Use::kSkin),
      TrunkBand(kSpine1, 0.07f, 0.19f, Use::kSkin),
      TrunkBand(kSpine2, 0.19f, 0.29f, Use::kSkin),
      TrunkBand(kSpine3, 0.29f, 1e3f, Use::kSkin),
      Capsule(kNeck, neck + V3{0, -0.03f, 0}, head + V3{0, 0.02f, -0.01f}, 0.058f, 0.052f),
      Ellipsoid(kHead, head + V3{0, 0.08f, 0.005f}, {0.077f, 0.112f, 0.097f}),
      Ellipsoid(kHead, head + V3{0, 0.015f, 0.04f}, {0.058f, 0.045f, 0.055f}),  // jaw
      Ellipsoid(kHead, head + V3{0, 0.066f, 0.098f}, {0.014f, 0.024f, 0.022f}),  // nose
      // left side, mirrored for the right
      Ellipsoid(kPelvis, {0.072f, -0.115f, -0.045f}, {0.085f, 0.095f, 0.085f}),  // buttock
      Capsule(kLeftCollar, {0.03f, 0.43f, -0.04f}, {0.17f, 0.425f, -0.045f}, 0.055f, 0.05f),
      Ellipsoid(kLeftShoulder, shoulder + V3{0.01f, 0, 0}, {0.055f, 0.052f, 0.052f}),
      Capsule(kLeftShoulder, shoulder, elbow, 0.048f, 0.038f),
      Capsule(kLeftElbow, elbow, wrist, 0.039f, 0.028f),
      Box(kLeftWrist, wrist + V3{0.085f, -0.004f, 0}, {0.068f, 0.003f, 0.026f}, 0.016f),
      Capsule(kLeftWrist, wrist + V3{0.025f, -0.008f, 0.025f},
              wrist + V3{0.075f, -0.012f, 0.068f}, 0.017f, 0.013f),  // thumb
      Capsule(kLeftHip, hip, knee, 0.09f, 0.055f),                   // thigh
      Capsule(kLeftKnee, knee, ankle, 0.05f, 0.034f),                 // shin
      Ellipsoid(kLeftKnee, Lerp(knee, ankle, 0.3f) + V3{0, 0, -0.02f},
                {0.048f, 0.1f, 0.05f}),                               // calf
      Ellipsoid(kLeftKnee, ankle, {0.04f, 0.035f, 0.042f}),           // malleoli
      Capsule(kLeftAnkle, ankle + V3{-0.005f, -0.045f, -0.03f}, foot + V3{0, 0, -0.01f},
              0.038f, 0.042f),                                        // heel to ball
      Ellipsoid(kLeftFoot, foot + V3{0, -0.005f, 0.035f}, {0.045f, 0.028f, 0.04f}),  // toes
  };
}

std::vector<Primitive> AllPrimitives() {
  std::vector<Primitive> all = LeftAndMidline();
  const size_t n = all.size();
  for (size_t i = 0; i < n; ++i) {
    Primitive m = all[i];
    if (m.a.x == 0.0f && m.b.x == 0.0f) continue;  // on the midline
    m.a.x = -m.a.x;
    m.b.x = -m.b.x;
    m.joint = JointMirror(m.joint);
    all.push_back(m);
  }
  return all;
}

const std::vector<Primitive>& Primitives() {
  static const std::vector<Primitive> kAll = AllPrimitives();
  return kAll;
}

// The field is a function of |x|, so the surface is exactly mirror-symmetric; below the
// soles it is cut by the floor plane, which makes them flat.
float Field(V3 p, float blend, float sole) {
  p.x = std::fabs(p.x);
  float d = 1e9f;
  for (const Primitive& s : Primitives())
    if (s.use != Use::kSkin) d = SmoothMin(d, PrimitiveDistance(s, p), blend);
  return std::max(d, sole - p.y);
}

// Forward differences; f0 is the field at p.
V3 FieldGradient(V3 p, float f0, float blend, float sole, float eps) {
  const float s = 1.0f / eps;
  return {(Field(p + V3{eps, 0, 0}, blend, sole) - f0) * s,
          (Field(p + V3{0, eps, 0}, blend, sole) - f0) * s,
          (Field(p + V3{0, 0, eps}, blend, sole) - f0) * s};
}

// A sampled field on a grid that is symmetric about x = 0 (an even number of samples in
// x, none on the midline); the soles lie half-way between two sample rows.
struct Grid {
  int nx = 0, ny = 0, nz = 0;
  float h = 0, y0 = 0, z0 = 0;
  std::vector<float> f;
  float X(int i) const { return (static_cast<float>(i) - 0.5f * static_cast<float>(nx - 1)) * h; }
  float Y(int j) const { return y0 + static_cast<float>(j) * h; }
  float Z(int k) const { return z0 + static_cast<float>(k) * h; }
  V3 At(int i, int j, int k) const { return {X(i), Y(j), Z(k)}; }
  size_t Index(int i, int j, int k) const {
    return (static_cast<size_t>(k) * static_cast<size_t>(ny) + static_cast<size_t>(j)) *
               static_cast<size_t>(nx) + static_cast<size_t>(i);
  }
  float F(int i, int j, int k) const { return f[Index(i, j, k)]; }
};

Grid SampleField(const MannequinParams& prm, float sole) {
  V3 lo{1e9f, 1e9f, 1e9f}, hi{-1e9f, -1e9f, -1e9f};
  for (const Primitive& s : Primitives()) {
    V3 a = s.a, b = s.a, r = s.r;
    if (s.shape == Shape::kTrunk) {
      for (const TrunkKey& k : kTrunkKeys) {
        lo = {std::min(lo.x, -k.a), std::min(lo.y, k.y), std::min(lo.z, k.cz - k.b)};
        hi = {std::max(hi.x, k.a), std::max(hi.y, k.y), std::max(hi.z, k.cz + k.b)};
      }
      continue;
    }
    if (s.shape == Shape::kCapsule) {
      b = s.b;
      const float m = std::max(s.ra, s.rb);
      r = {m, m, m};
    } else if (s.shape == Shape::kBox) {
      r = r + V3{s.ra, s.ra, s.ra};
    }
    lo = {std::min({lo.x, a.x - r.x, b.x - r.x}), std::min({lo.y, a.y - r.y, b.y - r.y}),
          std::min({lo.z, a.z - r.z, b.z - r.z})};
    hi = {std::max({hi.x, a.x + r.x, b.x + r.x}), std::max({hi.y, a.y + r.y, b.y + r.y}),
          std::max({hi.z, a.z + r.z, b.z + r.z})};
  }
  const float h = prm.voxel_size, pad = prm.blend_radius + 2.0f * h;
  const float xmax = std::max(std::fabs(lo.x), std::fabs(hi.x)) + pad;
  Grid g;
  g.h = h;
  g.nx = 2 * (static_cast<int>(std::ceil(xmax / h)) + 1);
  g.y0 = sole - 1.5f * h;
  g.ny = static_cast<int>(std::ceil((hi.y + pad - g.y0) / h)) + 1;
  g.z0 = lo.z - pad;
  g.nz = static_cast<int>(std::ceil((hi.z + pad - g.z0) / h)) + 1;
  g.f.assign(static_cast<size_t>(g.nx) * static_cast<size_t>(g.ny) * static_cast<size_t>(g.nz),
             0.0f);
  // Blocks of 4^3 samples far from the surface (judged at their centre, with a Lipschitz
  // margin of 2) take the centre's value: only signs matter there, as no crossed edge
  // touches them.
  constexpr int kBlock = 4;
  const int half = g.nx / 2;
  for (int bk = 0; bk < g.nz; bk += kBlock)
    for (int bj = 0; bj < g.ny; bj += kBlock)
      for (int bi = half; bi < g.nx; bi += kBlock) {
        const int ei = std::min(bi + kBlock, g.nx), ej = std::min(bj + kBlock, g.ny);
        const int ek = std::min(bk + kBlock, g.nz);
        const V3 c = (g.At(bi, bj, bk) + g.At(ei - 1, ej - 1, ek - 1)) * 0.5f;
        const float radius = Length(g.At(ei - 1, ej - 1, ek - 1) - c);
        const float fc = Field(c, prm.blend_radius, sole);
        const bool far = std::fabs(fc) > 2.0f * radius + 1.5f * h;
        for (int k = bk; k < ek; ++k)
          for (int j = bj; j < ej; ++j)
            for (int i = bi; i < ei; ++i) {
              float v = far ? fc : Field(g.At(i, j, k), prm.blend_radius, sole);
              // the outermost samples are outside by construction; make sure of it
              if (i == g.nx - 1 || j == 0 || j == g.ny - 1 || k == 0 || k == g.nz - 1)
                v = std::max(v, h);
              g.f[g.Index(i, j, k)] = v;
              g.f[g.Index(g.nx - 1 - i, j, k)] = v;
            }
      }
  return g;
}

// Cell configurations that would make surface nets non-manifold: a face whose corners
// alternate in/out, or in/out corners of the cube that are not each edge-connected.
bool BadCellMask(int mask) {
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = 1 << ((axis + 1) % 3), w = 1 << ((axis + 2) % 3);
      const int c0 = side << axis;
      const int in0 = (mask >> c0) & 1, in1 = (mask >> (c0 | u)) & 1;
      const int in2 = (mask >> (c0 | u | w)) & 1, in3 = (mask >> (c0 | w)) & 1;
      if (in0 == in2 && in1 == in3 && in0 != in1) return true;
    }
  for (int want = 0; want < 2; ++want) {
    int seen = 0, first = -1, count = 0;
    for (int c = 0; c < 8; ++c)
      if (((mask >> c) & 1) == want) {
        ++count;
        if (first < 0) first = c;
      }
    if (count == 0) continue;
    int stack[8], top = 0, reached = 0;
    stack[top++] = first;
    seen |= 1 << first;
    while (top > 0) {
      const int c = stack[--top];
      ++reached;
      for (int bit = 1; bit < 8; bit <<= 1) {
        const int d = c ^ bit;
        if (((mask >> d) & 1) == want && !(seen & (1 << d))) {
          seen |= 1 << d;
          stack[top++] = d;
        }
      }
    }
    if (reached != count) return true;
  }
  return false;
}

// Flips the sign of the least certain sample (smallest |f|, each at most once) of every
// bad cell, symmetrically in x, until no bad cell is left.
void RemoveAmbiguities(Grid& g) {
  static const auto kBad = [] {
    std::array<bool, 256> t{};
    for (int m = 0; m < 256; ++m) t[static_cast<size_t>(m)] = BadCellMask(m);
    return t;
  }();
  std::vector<char> fixed(g.f.size(), 0);
  const int half = g.nx / 2 - 1;  // the first cell column touching the midline
  for (int pass = 0; pass < 16; ++pass) {
    int flips = 0;
    for (int k = 0; k + 1 < g.nz; ++k)
      for (int j = 0; j + 1 < g.ny; ++j)
        for (int i = half; i + 1 < g.nx; ++i) {
          int mask = 0;
          for (int c = 0; c < 8; ++c)
            mask |= (g.F(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)) < 0.0f) << c;
          if (!kBad[static_cast<size_t>(mask)]) continue;
          size_t pick = g.f.size();
          int pick_i = 0;
          for (int c = 0; c < 8; ++c) {
            const int ci = i + (c & 1);
            const size_t s = g.Index(ci, j + ((c >> 1) & 1), k + ((c >> 2) & 1));
            if (fixed[s]) continue;
            if (pick == g.f.size() || std::fabs(g.f[s]) < std::fabs(g.f[pick])) {
              pick = s;
              pick_i = ci;
            }
          }
          if (pick == g.f.size()) continue;
          const float v = g.f[pick] < 0.0f ? 1e-5f * g.h : -1e-5f * g.h;
          const size_t mirror = pick - static_cast<size_t>(pick_i) +
                                static_cast<size_t>(g.nx - 1 - pick_i);
          g.f[pick] = g.f[mirror] = v;
          fixed[pick] = fixed[mirror] = 1;
          ++flips;
        }
    if (flips == 0) return;
  }
  throw std::runtime_error("mannequin mesh: ambiguous cells left after 16 passes");
}

// Naive surface nets: one vertex per cell that the surface crosses, at the mean of the
// crossings on the cell's edges; one quad per crossed grid edge, joining the vertices of
// the four cells around it.
void SurfaceNets(const Grid& g, MannequinMesh& mesh) {
  const int cx = g.nx - 1, cy = g.ny - 1, cz = g.nz - 1;
  const auto cell = [&](int i, int j, int k) {
    return (static_cast<size_t>(k) * static_cast<size_t>(cy) + static_cast<size_t>(j)) *
               static_cast<size_t>(cx) + static_cast<size_t>(i);
  };
  std::vector<int> cell_vertex(
      static_cast<size_t>(cx) * static_cast<size_t>(cy) * static_cast<size_t>(cz), -1);
  for (int k = 0; k < cz; ++k)
    for (int j = 0; j < cy; ++j)
      for (int i = 0; i < cx; ++i) {
        float f[8];
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          f[c] = g.F(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          inside += f[c] < 0.0f;
        }
        if (inside == 0 || inside == 8) continue;
        V3 sum{};
        int n = 0;
        for (int c = 0; c < 8; ++c)
          for (int bit = 1; bit < 8; bit <<= 1) {
            const int d = c | bit;
            if (d == c || (f[c] < 0.0f) == (f[d] < 0.0f)) continue;
            const float t = f[c] / (f[c] - f[d]);
            const V3 pc = g.At(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
            const V3 pd = g.At(i + (d & 1), j + ((d >> 1) & 1), k + ((d >> 2) & 1));
            sum = sum + Lerp(pc, pd, t);
            ++n;
          }
        cell_vertex[cell(i, j, k)] = static_cast<int>(mesh.vertices.size());
        const V3 p = sum * (1.0f / static_cast<float>(n));
        mesh.vertices.push_back({p.x, p.y, p.z});
      }
  // quads, counter-clockwise seen from the outside (the side of the outside sample)
  const auto emit = [&](int v0, int v1, int v2, int v3, bool flip) {
    if (flip) std::swap(v1, v3);
    const auto& p = mesh.vertices;
    const auto dist2 = [&](int a, int b) {
      const V3 d = V3{p[a][0], p[a][1], p[a][2]} - V3{p[b][0], p[b][1], p[b][2]};
      return Dot(d, d);
    };
    if (dist2(v0, v2) <= dist2(v1, v3)) {
      mesh.triangles.push_back({v0, v1, v2});
      mesh.triangles.push_back({v0, v2, v3});
    } else {
      mesh.triangles.push_back({v0, v1, v3});
      mesh.triangles.push_back({v1, v2, v3});
    }
  };
  const auto cv = [&](int i, int j, int k) { return cell_vertex[cell(i, j, k)]; };
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const bool in = g.F(i, j, k) < 0.0f;
        if (i + 1 < g.nx && j > 0 && k > 0 && j < cy && k < cz && in != (g.F(i + 1, j, k) < 0.0f))
          emit(cv(i, j - 1, k - 1), cv(i, j, k - 1), cv(i, j, k), cv(i, j - 1, k), !in);
        if (j + 1 < g.ny && i > 0 && k > 0 && i < cx && k < cz && in != (g.F(i, j + 1, k) < 0.0f))
          emit(cv(i - 1, j, k - 1), cv(i - 1, j, k), cv(i, j, k), cv(i, j, k - 1), !in);
        if (k + 1 < g.nz && i > 0 && j > 0 && i < cx && j < cy && in != (g.F(i, j, k + 1) < 0.0f))
          emit(cv(i - 1, j - 1, k), cv(i, j - 1, k), cv(i, j, k), cv(i - 1, j, k), !in);
      }
  // mirror map: cell i <-> cell cx - 1 - i
  mesh.mirror.assign(mesh.vertices.size(), -1);
  for (int k = 0; k < cz; ++k)
    for (int j = 0; j < cy; ++j)
      for (int i = 0; i < cx; ++i) {
        const int v = cv(i, j, k);
        if (v >= 0) mesh.mirror[static_cast<size_t>(v)] = cv(cx - 1 - i, j, k);
      }
}

// Moves the vertices of the left half (and the midline) onto the zero level set with a
// few Newton steps (each at most half a voxel), then mirrors them onto the right half.
void ProjectAndMirror(const MannequinParams& prm, float sole, MannequinMesh& mesh) {
  const float h = prm.voxel_size;
  const size_t n = mesh.vertices.size();
  std::vector<char> master(n);
  for (size_t v = 0; v < n; ++v)
    master[v] = mesh.mirror[v] == static_cast<int>(v) || mesh.vertices[v][0] > 0.0f;
  for (size_t v = 0; v < n; ++v) {
    if (!master[v]) continue;
    const bool midline = mesh.mirror[v] == static_cast<int>(v);
    auto& q = mesh.vertices[v];
    V3 p{midline ? 0.0f : q[0], q[1], q[2]};
    for (int s = 0; s < prm.projection_steps; ++s) {
      const float f = Field(p, prm.blend_radius, sole);
      V3 grad = FieldGradient(p, f, prm.blend_radius, sole, 0.05f * h);
      if (midline) grad.x = 0.0f;  // the field is even in x
      const float g2 = Dot(grad, grad);
      if (g2 < 1e-8f) break;
      V3 step = grad * (-f / g2);
      const float len = Length(step);
      if (len > 0.5f * h) step = step * (0.5f * h / len);
      p = p + step;
      if (midline) p.x = 0.0f;
    }
    q = {p.x, p.y, p.z};
  }
  for (size_t v = 0; v < n; ++v) {
    if (master[v]) continue;
    const auto& m = mesh.vertices[static_cast<size_t>(mesh.mirror[v])];
    mesh.vertices[v] = {-m[0], m[1], m[2]};
  }
}

// Skinning weights: for each joint, the distance from the vertex to that joint's parts
// beyond the nearest part gives w = exp(-(excess / falloff)^2); left-side joints fade out
// over 6 cm across the midline (and right-side ones likewise), so only the crotch and
// the midline blend both sides. The heaviest joint is the vertex's part (a midline joint
// for vertices on the midline); the top four are kept and normalised. No rule depends on
// the part, so the weights vary continuously over the surface.
void Skin(const MannequinParams& prm, MannequinMesh& mesh) {
  constexpr float kSideFade = 0.06f;
  const auto& prims = Primitives();
  std::array<float, kNumJoints> side;  // +1 left, -1 right, 0 midline
  for (int j = 0; j < kNumJoints; ++j) {
    const float x = RestPosition(j)[0];
    side[static_cast<size_t>(j)] = JointMirror(j) == j ? 0.0f : (x > 0 ? 1.0f : -1.0f);
  }
  mesh.skin.assign(mesh.vertices.size(), {});
  mesh.part.assign(mesh.vertices.size(), 0);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const V3 p{mesh.vertices[v][0], mesh.vertices[v][1], mesh.vertices[v][2]};
    const bool midline = mesh.mirror[v] == static_cast<int>(v);
    std::array<float, kNumJoints> d, fade, w;
    d.fill(1e9f);
    for (const Primitive& s : prims)
      if (s.use != Use::kField)
        d[static_cast<size_t>(s.joint)] =
            std::min(d[static_cast<size_t>(s.joint)], PrimitiveDistance(s, p));
    float dmin = 1e9f;
    for (size_t j = 0; j < d.size(); ++j) {
      fade[j] = side[j] == 0.0f ? 1.0f : std::clamp(0.5f + side[j] * p.x / kSideFade, 0.0f, 1.0f);
      if (fade[j] > 0.0f) dmin = std::min(dmin, d[j]);
    }
    int best = 0;
    for (int j = 0; j < kNumJoints; ++j) {
      const size_t u = static_cast<size_t>(j);
      const float e = (d[u] - dmin) / prm.skin_falloff;
      w[u] = fade[u] * std::exp(-e * e);
      if ((!midline || side[u] == 0.0f) && w[u] > w[static_cast<size_t>(best)]) best = j;
    }
    mesh.part[v] = best;
    std::array<SkinInfluence, kNumJoints> cand;
    int n = 0;
    for (int j = 0; j < kNumJoints; ++j)
      if (w[static_cast<size_t>(j)] > 0.0f)
        cand[static_cast<size_t>(n++)] = {j, w[static_cast<size_t>(j)]};
    std::stable_sort(cand.begin(), cand.begin() + n, [](const auto& a, const auto& b) {
      return a.weight > b.weight;
    });
    n = std::min(n, kMaxInfluences);
    if (midline) {  // keep left/right pairs whole so the weights stay symmetric
      int kept = 0;
      for (int i = 0; i < n; ++i) {
        const int j = cand[static_cast<size_t>(i)].joint;
        bool whole = JointMirror(j) == j;
        for (int k = 0; k < n && !whole; ++k)
          whole = cand[static_cast<size_t>(k)].joint == JointMirror(j);
        if (whole) cand[static_cast<size_t>(kept++)] = cand[static_cast<size_t>(i)];
      }
      n = kept;
    }
    float total = 0.0f;
    for (int i = 0; i < n; ++i) total += cand[static_cast<size_t>(i)].weight;
    for (int i = 0; i < n; ++i) {
      SkinInfluence s = cand[static_cast<size_t>(i)];
      s.weight /= total;
      mesh.skin[v][static_cast<size_t>(i)] = s;
    }
  }
}

void CheckParams(const MannequinParams& p) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("mannequin mesh: " + what);
  };
  if (!(p.voxel_size >= 0.005f && p.voxel_size <= 0.05f))
    bad("voxel_size must be in [0.005, 0.05] m");
  if (!(p.blend_radius >= 0.0f && p.blend_radius <= 0.1f))
    bad("blend_radius must be in [0, 0.1] m");
  if (!(p.skin_falloff > 0.001f && p.skin_falloff <= 0.5f))
    bad("skin_falloff must be in (0.001, 0.5] m");
  if (p.projection_steps < 0 || p.projection_steps > 10) bad("projection_steps must be in [0, 10]");
}

}  // namespace

float MannequinDistance(const std::array<float, 3>& p, float blend_radius) {
  return Field({p[0], p[1], p[2]}, blend_radius, -RestPelvisHeight());
}

MannequinMesh BuildMannequinMesh(const MannequinParams& params) {
  CheckParams(params);
  const float sole = -RestPelvisHeight();
  Grid grid = SampleField(params, sole);
  RemoveAmbiguities(grid);
  MannequinMesh mesh;
  SurfaceNets(grid, mesh);
  ProjectAndMirror(params, sole, mesh);
  Skin(params, mesh);
  return mesh;
}

float SignedVolume(const MannequinMesh& mesh) {
  double vol = 0.0;  // divergence theorem: sum of signed tetrahedra with the origin
  for (const auto& t : mesh.triangles) {
    const auto& a = mesh.vertices[static_cast<size_t>(t[0])];
    const auto& b = mesh.vertices[static_cast<size_t>(t[1])];
    const auto& c = mesh.vertices[static_cast<size_t>(t[2])];
    vol += (static_cast<double>(a[0]) * (b[1] * c[2] - b[2] * c[1]) +
            static_cast<double>(a[1]) * (b[2] * c[0] - b[0] * c[2]) +
            static_cast<double>(a[2]) * (b[0] * c[1] - b[1] * c[0])) / 6.0;
  }
  return static_cast<float>(vol);
}

std::array<float, 3> BoundsMin(const MannequinMesh& mesh) {
  std::array<float, 3> lo = {1e9f, 1e9f, 1e9f};
  for (const auto& v : mesh.vertices)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]);
  return lo;
}

std::array<float, 3> BoundsMax(const MannequinMesh& mesh) {
  std::array<float, 3> hi = {-1e9f, -1e9f, -1e9f};
  for (const auto& v : mesh.vertices)
    for (int a = 0; a < 3; ++a) hi[a] = std::max(hi[a], v[a]);
  return hi;
}

}  // namespace dip
