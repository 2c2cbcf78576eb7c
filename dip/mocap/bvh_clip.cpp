// BvhClip checks and conversions to and from MocapMotion (conventions in bvh.h).
#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include "dip/mocap/bvh.h"

namespace dip {
namespace {

constexpr double kRotationTolerance = 1e-4;  // max |R^T R - I| accepted as a rotation

bool Finite(const mocap::Vec3& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

bool IsRotation(const mocap::Mat3& r) {
  for (double v : r) {
    if (!std::isfinite(v)) return false;
  }
  return mocap::OrthonormalityError(r) < kRotationTolerance && mocap::Determinant(r) > 0.0;
}

}  // namespace

void CheckBvhClip(const BvhClip& clip, const std::string& context) {
  const auto fail = [&](const std::string& reason) { throw std::runtime_error(context + ": " + reason); };
  const size_t n = clip.names.size();
  if (n == 0) fail("clip has no joints");
  if (clip.parents.size() != n || clip.offsets.size() != n) {
    fail("names, parents and offsets must have one entry per joint");
  }
  if (!clip.end_sites.empty() && clip.end_sites.size() != n) fail("end_sites must be empty or one per joint");
  if (!(clip.fps > 0.0) || !std::isfinite(clip.fps)) fail("fps must be positive");
  std::unordered_set<std::string> seen;
  for (size_t j = 0; j < n; ++j) {
    const std::string& name = clip.names[j];
    if (name.empty() || name.find_first_of(" \t\r\n{}") != std::string::npos) {
      fail("joint " + std::to_string(j) + " has an empty name or one with blanks or braces");
    }
    if (!seen.insert(name).second) fail("joint name '" + name + "' used twice");
    const int parent = clip.parents[j];
    if (j == 0 && parent != -1) fail("joint 0 must be the root (parent -1)");
    if (j > 0 && (parent < 0 || parent >= static_cast<int>(j))) {
      fail("joint '" + name + "' must have a parent listed before it");
    }
    if (!Finite(clip.offsets[j]) || (!clip.end_sites.empty() && !Finite(clip.end_sites[j]))) {
      fail("joint '" + name + "' has a non-finite offset");
    }
  }
  if (clip.root_position.size() != clip.local_rot.size()) {
    fail("root_position and local_rot must have one entry per frame");
  }
  for (size_t f = 0; f < clip.local_rot.size(); ++f) {
    if (!Finite(clip.root_position[f]))
      fail("frame " + std::to_string(f) + " has a non-finite root position");
    if (clip.local_rot[f].size() != n)
      fail("frame " + std::to_string(f) + " does not have one rotation per joint");
    for (size_t j = 0; j < n; ++j) {
      if (!IsRotation(clip.local_rot[f][j])) {
        fail("frame " + std::to_string(f) + ", joint '" + clip.names[j] + "': not a rotation matrix");
      }
    }
  }
}

BvhClip ToBvhClip(const MocapMotion& motion) {
  CheckMocapMotion(motion);
  BvhClip clip;
  clip.fps = motion.fps;
  for (const MocapJoint& joint : motion.joints) {
    clip.names.push_back(joint.name);
    clip.parents.push_back(joint.parent);
    clip.offsets.push_back(joint.offset);
    clip.end_sites.push_back(mocap::Scale(joint.bone_dir, joint.bone_length));
  }
  const int frames = motion.NumFrames();
  clip.root_position.resize(frames);
  clip.local_rot.assign(frames, std::vector<mocap::Mat3>(motion.joints.size()));
  for (int f = 0; f < frames; ++f) {
    clip.root_position[f] = mocap::Sub(motion.global_pos[f][0], motion.joints[0].offset);
    for (int j = 0; j < motion.NumJoints(); ++j) clip.local_rot[f][j] = motion.LocalRotation(f, j);
  }
  return clip;
}

MocapMotion ToMocapMotion(const BvhClip& clip, const std::string& source) {
  CheckBvhClip(clip, source);
  MocapMotion motion;
  motion.source = source;
  motion.fps = clip.fps;
  const size_t n = clip.names.size();
  for (size_t j = 0; j < n; ++j) {
    MocapJoint joint;
    joint.name = clip.names[j];
    joint.parent = clip.parents[j];
    joint.offset = clip.offsets[j];
    motion.joints.push_back(joint);
  }
  SetBonesFromChildren(&motion, clip.end_sites);
  const int frames = clip.NumFrames();
  motion.global_rot.assign(frames, std::vector<mocap::Mat3>(n));
  motion.global_pos.assign(frames, std::vector<mocap::Vec3>(n));
  for (int f = 0; f < frames; ++f) {
    std::vector<mocap::Mat3>& rot = motion.global_rot[f];
    std::vector<mocap::Vec3>& pos = motion.global_pos[f];
    rot[0] = clip.local_rot[f][0];
    pos[0] = mocap::Add(clip.offsets[0], clip.root_position[f]);
    for (size_t j = 1; j < n; ++j) {
      const int p = clip.parents[j];
      rot[j] = mocap::Mul(rot[p], clip.local_rot[f][j]);
      pos[j] = mocap::Add(pos[p], mocap::Mul(rot[p], clip.offsets[j]));
    }
  }
  return motion;
}

}  // namespace dip
