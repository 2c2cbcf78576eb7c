#pragma once
// The canonical skeleton: the 22 SMPL-X body joints in SMPL order, with one adult body's
// rest pose. The rest pose is a T-pose in SMPL's own body frame (x = the body's left,
// y = up, z = forward) so that local joint rotations mean what SMPL-X's mean; the global
// orientation maps that frame into our z-up world, exactly as AMASS does.
#include <array>
#include <string_view>

namespace dip {

constexpr int kNumJoints = 22;

enum Joint : int {
  kPelvis = 0, kLeftHip, kRightHip, kSpine1, kLeftKnee, kRightKnee, kSpine2,
  kLeftAnkle, kRightAnkle, kSpine3, kLeftFoot, kRightFoot, kNeck, kLeftCollar,
  kRightCollar, kHead, kLeftShoulder, kRightShoulder, kLeftElbow, kRightElbow,
  kLeftWrist, kRightWrist
};

// SMPL names, e.g. "pelvis", "left_hip", ..., "right_wrist".
std::string_view JointName(int joint);
// -1 for the pelvis.
int JointParent(int joint);
// The joint's left/right counterpart (itself on the midline); used for mirroring.
int JointMirror(int joint);
// Index of a joint by SMPL name, or -1.
int JointByName(std::string_view name);

// Rest-pose offset of `joint` from its parent, metres, in the body frame (pelvis: 0).
std::array<float, 3> RestOffset(int joint);
// Rest-pose position of `joint` in the body frame with the pelvis at the origin.
std::array<float, 3> RestPosition(int joint);

// Fixed rotation taking SMPL's body frame (x left, y up, z forward) to the world frame
// of a body standing upright and facing +y in our z-up world: columns are the images of
// the body axes. Row-major 3x3.
std::array<float, 9> BodyToWorldUpright();

// Vertical distance from the pelvis to the soles in the rest pose (standing height of
// the pelvis), metres.
float RestPelvisHeight();

}  // namespace dip
