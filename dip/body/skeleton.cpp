#include "dip/body/skeleton.h"

#include <cmath>

namespace dip {
namespace {

constexpr std::array<const char*, kNumJoints> kNames = {
    "pelvis",       "left_hip",       "right_hip",      "spine1",      "left_knee",
    "right_knee",   "spine2",         "left_ankle",     "right_ankle", "spine3",
    "left_foot",    "right_foot",     "neck",           "left_collar", "right_collar",
    "head",         "left_shoulder",  "right_shoulder", "left_elbow",  "right_elbow",
    "left_wrist",   "right_wrist"};

constexpr std::array<int, kNumJoints> kParents = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7,
                                                  8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19};

constexpr std::array<int, kNumJoints> kMirror = {0,  2,  1,  3,  5,  4,  6,  8,  7,  9,  11,
                                                 10, 12, 14, 13, 15, 17, 16, 19, 18, 21, 20};

struct Segment {
  float dx, dy, dz;  // direction of the bone from the parent (SMPL's rest pose)
  float length;      // metres, from the mocap skeletons (docs/body.md)
};

// Left side and midline only; the right side mirrors x. Directions are those of SMPL's
// neutral rest pose; lengths are the means over the 11 staged ASF subjects printed by
// scripts/derive_body_lengths.py, with the adjustments listed in docs/body.md.
Segment LeftSegment(int joint) {
  constexpr float kTrunkScale = 0.4704f / 0.523f;  // mocap trunk / SMPL trunk
  switch (joint) {
    case kLeftHip:      return {0.0713f, -0.0907f, -0.0043f, 0.1409f};
    case kLeftKnee:     return {0.0345f, -0.3618f, -0.0070f, 0.4053f};
    case kLeftAnkle:    return {-0.0154f, -0.3957f, -0.0384f, 0.4288f};
    case kLeftFoot:     return {0.0312f, -0.0555f, 0.1294f, 0.1313f};
    case kSpine1:       return {0.0f, 0.1144f, -0.0297f, 0.1182f * kTrunkScale};
    case kSpine2:       return {0.0f, 0.1280f, 0.0030f, 0.1280f * kTrunkScale};
    case kSpine3:       return {0.0f, 0.0540f, 0.0260f, 0.0599f * kTrunkScale};
    case kNeck:         return {0.0f, 0.2140f, -0.0370f, 0.2172f * kTrunkScale};
    case kHead:         return {0.0f, 0.0663f, 0.0486f, 0.0932f};
    case kLeftCollar:   return {0.0729f, 0.1279f, -0.0386f, 0.1522f * kTrunkScale};
    case kLeftShoulder: return {0.0952f, 0.0311f, -0.0064f, 0.1203f};
    case kLeftElbow:    return {0.2472f, -0.0097f, -0.0161f, 0.2858f};
    case kLeftWrist:    return {0.2532f, 0.0021f, 0.0004f, 0.2400f};
    default:            return {0.0f, 0.0f, 0.0f, 0.0f};
  }
}

}  // namespace

std::string_view JointName(int joint) { return kNames.at(static_cast<size_t>(joint)); }
int JointParent(int joint) { return kParents.at(static_cast<size_t>(joint)); }
int JointMirror(int joint) { return kMirror.at(static_cast<size_t>(joint)); }

int JointByName(std::string_view name) {
  for (int j = 0; j < kNumJoints; ++j)
    if (name == kNames[static_cast<size_t>(j)]) return j;
  return -1;
}

std::array<float, 3> RestOffset(int joint) {
  if (joint == kPelvis) return {0.0f, 0.0f, 0.0f};
  const int mirror = JointMirror(joint);
  const bool right = mirror != joint && (JointName(joint).substr(0, 5) == "right");
  const Segment s = LeftSegment(right ? mirror : joint);
  const float norm = std::sqrt(s.dx * s.dx + s.dy * s.dy + s.dz * s.dz);
  const float k = s.length / norm;
  return {(right ? -s.dx : s.dx) * k, s.dy * k, s.dz * k};
}

std::array<float, 3> RestPosition(int joint) {
  std::array<float, 3> p = {0.0f, 0.0f, 0.0f};
  for (int j = joint; j > 0; j = JointParent(j)) {
    const auto o = RestOffset(j);
    for (int a = 0; a < 3; ++a) p[a] += o[a];
  }
  return p;
}

std::array<float, 9> BodyToWorldUpright() {
  // body x (left) -> world -x, body y (up) -> world +z, body z (forward) -> world +y
  return {-1.0f, 0.0f, 0.0f,  //
          0.0f,  0.0f, 1.0f,  //
          0.0f,  1.0f, 0.0f};
}

float RestPelvisHeight() {
  // The sole is about 2 cm below the foot (toe base) joint of the rest pose.
  constexpr float kSoleBelowToeJoint = 0.02f;
  return -RestPosition(kLeftFoot)[1] + kSoleBelowToeJoint;
}

}  // namespace dip
