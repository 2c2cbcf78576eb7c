#pragma once
// BVH (Biovision hierarchy) reading, writing and conversion to and from MocapMotion.
//
// Convention (column vectors): a joint's rotation channels multiply in the listed order,
// R_local = R(c1) R(c2) R(c3) in degrees (`Zrotation Xrotation Yrotation` is Rz Rx Ry);
// position channels add to the OFFSET:
//   R_j = R_parent R_local,  p_j = p_parent + R_parent (OFFSET_j + position channels_j),
//   root: R_root = R_local, p_root = OFFSET_root + position channels.
// So global_rot[f][j] of MocapMotion moves the segments from joint j to its children and
// to its End Site (mocap_motion.h); all channels zero is the rest pose (identity).
#include <string>
#include <vector>

#include "dip/mocap/mocap_motion.h"

namespace dip {

// Length unit of the cgspeed CMU BVH files (the ASF unit, 1/0.45 inch).
constexpr double kCmuBvhMetresPerUnit = 0.0254 / 0.45;

// Reads any BVH hierarchy: any channel order per joint, position channels on any joint,
// End Sites, any indentation (cgspeed starts some lines in column 0), CRLF or LF.
// fps_override > 0 replaces the `Frame Time` (the cgspeed headers say 120 Hz even for the
// 60 Hz trials: take the rate from labels.tsv); otherwise fps = 1 / Frame Time, rounded to
// an integer when within 0.01 of one. Lengths are multiplied by scale_to_metres; files
// written by WriteBvh are in metres (read them with scale_to_metres = 1).
// Joints are returned in file order; End Sites become bone_dir/bone_length of their joint.
// Throws std::runtime_error("<path>:<line>: <reason>") for a missing, truncated or
// malformed file, a frame line with the wrong number of values or non-numeric values.
MocapMotion ReadBvh(const std::string& path, double fps_override = 0.0,
                    double scale_to_metres = kCmuBvhMetresPerUnit);

// A BVH clip of any hierarchy, ready to write.
struct BvhClip {
  std::vector<std::string> names;      // per joint, without blanks or braces
  std::vector<int> parents;            // -1 for joint 0 only; parents before children
  std::vector<mocap::Vec3> offsets;    // metres, written as given (y up is the caller's business);
                                       // the root's offset is its rest position
  std::vector<mocap::Vec3> end_sites;  // per joint (or empty): End Site offset of each leaf, metres
  double fps = 30.0;
  std::vector<mocap::Vec3> root_position;           // [frame] root channels: p_root = offsets[0] + this
  std::vector<std::vector<mocap::Mat3>> local_rot;  // [frame][joint] R_parent^T R_joint (root: R_root)

  int NumFrames() const { return static_cast<int>(local_rot.size()); }
};

// Throws std::runtime_error("<context>: <reason>") unless the clip is consistent (sizes,
// one root at index 0, parents before children, names, finite values, rotation matrices).
void CheckBvhClip(const BvhClip& clip, const std::string& context);

// Writes `clip` with channels `Zrotation Xrotation Yrotation` (the root adds
// `Xposition Yposition Zposition` first), 6 decimals, joints in depth-first order
// (children in index order), an End Site for every leaf. Writes `path + ".tmp"` and then
// renames it, so a failed export never leaves a half-written file. Throws
// std::runtime_error naming the path.
void WriteBvh(const std::string& path, const BvhClip& clip);

// Local rotations R_parent^T R_joint, root channels = root position - root offset,
// end_sites from each joint's bone_dir * bone_length. ToMocapMotion(ToBvhClip(m)) has the
// joints, offsets, rotations and positions of m.
BvhClip ToBvhClip(const MocapMotion& motion);
// Forward kinematics of a clip (the convention above); bone_dir/bone_length from the
// first child with a non-zero offset, else the End Site.
MocapMotion ToMocapMotion(const BvhClip& clip, const std::string& source);

}  // namespace dip
