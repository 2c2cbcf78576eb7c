#include "dip/mocap/mocap_motion.h"

#include <stdexcept>

namespace dip {
namespace {

constexpr double kMinBoneLength = 1e-9;  // metres; shorter offsets count as zero

}  // namespace

int MocapMotion::JointIndex(std::string_view name) const {
  for (size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].name == name) return static_cast<int>(j);
  }
  return -1;
}

mocap::Vec3 MocapMotion::BoneEnd(int frame, int joint) const {
  const MocapJoint& jt = joints.at(joint);
  const mocap::Vec3 bone = mocap::Scale(jt.bone_dir, jt.bone_length);
  return mocap::Add(global_pos.at(frame).at(joint), mocap::Mul(global_rot[frame][joint], bone));
}

mocap::Mat3 MocapMotion::LocalRotation(int frame, int joint) const {
  const std::vector<mocap::Mat3>& rot = global_rot.at(frame);
  const int parent = joints.at(joint).parent;
  if (parent < 0) return rot.at(joint);
  return mocap::Mul(mocap::Transpose(rot.at(parent)), rot.at(joint));
}

std::vector<int> MocapMotion::Children(int joint) const {
  std::vector<int> out;
  for (size_t c = 0; c < joints.size(); ++c) {
    if (joints[c].parent == joint) out.push_back(static_cast<int>(c));
  }
  return out;
}

void CheckMocapMotion(const MocapMotion& motion) {
  const auto fail = [&](const std::string& reason) {
    throw std::runtime_error(motion.source + ": " + reason);
  };
  if (motion.joints.empty()) fail("motion has no joints");
  for (size_t j = 0; j < motion.joints.size(); ++j) {
    const int parent = motion.joints[j].parent;
    if (j == 0 && parent != -1) fail("joint 0 must be the root");
    if (j > 0 && (parent < 0 || parent >= static_cast<int>(j))) {
      fail("joint '" + motion.joints[j].name + "' must have a parent listed before it");
    }
  }
  if (motion.global_pos.size() != motion.global_rot.size()) {
    fail("global_pos and global_rot have different frame counts");
  }
  for (size_t f = 0; f < motion.global_rot.size(); ++f) {
    if (motion.global_rot[f].size() != motion.joints.size() ||
        motion.global_pos[f].size() != motion.joints.size()) {
      fail("frame " + std::to_string(f) + " does not have one entry per joint");
    }
  }
}

void SetBonesFromChildren(MocapMotion* motion, const std::vector<mocap::Vec3>& end_sites) {
  const size_t n = motion->joints.size();
  std::vector<bool> done(n, false);
  for (size_t c = 0; c < n; ++c) {
    const int parent = motion->joints[c].parent;
    if (parent < 0 || done[parent]) continue;
    const double length = mocap::Norm(motion->joints[c].offset);
    if (length <= kMinBoneLength) continue;
    motion->joints[parent].bone_dir = mocap::Scale(motion->joints[c].offset, 1.0 / length);
    motion->joints[parent].bone_length = length;
    done[parent] = true;
  }
  for (size_t j = 0; j < n; ++j) {
    if (done[j]) continue;
    MocapJoint& joint = motion->joints[j];
    joint.bone_dir = {0, 0, 0};
    joint.bone_length = 0.0;
    if (j >= end_sites.size()) continue;
    const double length = mocap::Norm(end_sites[j]);
    if (length <= kMinBoneLength) continue;
    joint.bone_dir = mocap::Scale(end_sites[j], 1.0 / length);
    joint.bone_length = length;
  }
}

}  // namespace dip
