#pragma once
// A parsed skeleton motion from a motion-capture file (ASF/AMC or BVH), in the source's
// own frame (y up), in metres, with global joint rotations and positions per frame.
//
// Which rotation moves which bone (the same rule for both formats): joint j sits at the
// start of the bone it rotates; global_rot[f][j] maps the rest pose to frame f in the
// world frame and carries every segment that leaves joint j:
//   global_pos[f][c] = global_pos[f][j] + global_rot[f][j] * offset[c]   (c a child of j)
//   bone end of j    = global_pos[f][j] + global_rot[f][j] * bone_dir[j] * bone_length[j]
// At the rest pose every global rotation is the identity and
// global_pos[c] = global_pos[j] + offset[c].
//
// ASF/AMC: joint 0 is the root, every other joint is one ASF bone placed at the bone's
//   start (its parent bone's end). global_rot of bone b moves bone b itself (from its
//   start to its end = the start of its children): offset[c] = direction_b * length_b for
//   every child c of b, and bone_dir/bone_length are b's `direction` and `length`. The
//   root's rotation moves the bones that hang from it only through composition (their
//   offsets from the root are zero); its bone_length is 0.
// BVH: joint j is a JOINT/ROOT; global_rot of j moves the segments from j to each child
//   JOINT (their OFFSETs) and to its End Site. bone_dir/bone_length describe the first
//   child with a non-zero offset, else the End Site, else they are zero. (Position
//   channels on a non-root JOINT, rare, add to that joint's offset in their frame.)
#include <string>
#include <string_view>
#include <vector>

#include "dip/mocap/mocap_math.h"

namespace dip {

struct MocapJoint {
  std::string name;
  int parent = -1;           // -1: the root; parents come before their children
  mocap::Vec3 offset{};      // rest offset from the parent joint, metres, source frame (y up);
                             // the root's offset is its rest position
  mocap::Vec3 bone_dir{};    // unit direction of the bone this joint rotates (rest pose), or 0
  double bone_length = 0.0;  // metres, length of that bone (0 if none)
};

struct MocapMotion {
  std::string source;  // file path
  double fps = 0.0;
  std::vector<MocapJoint> joints;
  // [frame][joint]: GLOBAL rotation (rest -> current, world frame) and GLOBAL position (m).
  std::vector<std::vector<mocap::Mat3>> global_rot;
  std::vector<std::vector<mocap::Vec3>> global_pos;

  int NumFrames() const { return static_cast<int>(global_rot.size()); }
  int NumJoints() const { return static_cast<int>(joints.size()); }
  // Index of the joint called `name` (exact match), or -1.
  int JointIndex(std::string_view name) const;
  // End of the bone that joint j rotates, at frame f (the joint itself if it has no bone).
  mocap::Vec3 BoneEnd(int frame, int joint) const;
  // Rotation of joint j relative to its parent at frame f: R_parent^T R_j (root: R_j).
  mocap::Mat3 LocalRotation(int frame, int joint) const;
  // The joints whose parent is j, in index order.
  std::vector<int> Children(int joint) const;
};

// Throws std::runtime_error("<source>: <reason>") unless the joints form one tree rooted
// at joint 0 with parents before children and every frame has one entry per joint.
void CheckMocapMotion(const MocapMotion& motion);

// Sets bone_dir/bone_length of every joint from its first child with a non-zero offset,
// else from end_sites[j] (rest offset of joint j's end, metres; may be empty or zero).
void SetBonesFromChildren(MocapMotion* motion, const std::vector<mocap::Vec3>& end_sites);

}  // namespace dip
