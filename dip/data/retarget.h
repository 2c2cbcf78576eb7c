#pragma once
// Retargeting a parsed mocap motion (ASF/AMC or BVH, y up) onto our 22-joint skeleton:
// each of our joints takes the global rotation of the source bone it corresponds to,
// corrected by the fixed rest-pose alignment A_j that turns our rest bone direction into
// the source's (so the bone points exactly where the source bone points; twist follows
// the source):  G_ours(j) = W * G_src(s(j)) * A_j,  W: y-up -> z-up.
// Local rotations follow from the globals; the pelvis translation is the source root
// scaled by the ratio of leg lengths, then shifted so the soles touch the floor (z = 0).
#include <ATen/core/Tensor.h>

#include <array>
#include <string>

#include "dip/body/skeleton.h"
#include "dip/mocap/mocap_motion.h"

namespace dip {

// For each of our joints, the name of the source joint whose rotation it takes.
struct RetargetMap {
  std::string name;
  std::array<std::string, kNumJoints> source;
};
RetargetMap AcclaimRetargetMap();  // CMU/HDM05 ASF bone names (root, lfemur, ...)
RetargetMap CgspeedRetargetMap();  // cgspeed BVH joint names (Hips, LeftHip, ...)
// Picks the map whose names all exist in the motion; throws naming the source otherwise.
const RetargetMap& DetectRetargetMap(const MocapMotion& motion);

struct RetargetedMotion {
  at::Tensor pose;            // [F, 69] float64 pose records, world z up, source frame rate
  double fps = 0.0;
  double leg_scale = 1.0;     // our leg length / the source's
  double floor_shift = 0.0;   // metres the motion was lowered to put the soles on z = 0
};

// rest_joints: [22, 3] body-frame rest positions of our skeleton.
RetargetedMotion Retarget(const MocapMotion& motion, const at::Tensor& rest_joints);

// Per-frame height of the lowest sole point (heels and toe tips, estimated from the ankle
// and foot joints of our skeleton) of pose [F, 69].
at::Tensor SoleHeights(const at::Tensor& pose, const at::Tensor& rest_joints);

}  // namespace dip
