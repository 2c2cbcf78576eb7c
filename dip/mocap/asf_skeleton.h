#pragma once
// Acclaim ASF skeleton reader (CMU and HDM05 "VICON BodyBuilder" skeletons).
//
// Units: `:units length L` means one file unit is 0.0254 / L metres (1/L inch; CMU and
// HDM05 use L = 0.45); `angle deg|rad` applies to the axis/orientation values here and to
// the AMC values unless the AMC says :DEGREES or :RADIANS itself.
// Rotations (column vectors): C_b = E(`axis` angles in the listed order, e.g. XYZ), where
// E applies the first listed angle first, so XYZ gives Rz Ry Rx (mocap_math.h).
#include <string>
#include <string_view>
#include <vector>

#include "dip/mocap/mocap_math.h"

namespace dip {

// Channel codes of the root `order` and the bone `dof` lists.
enum AsfChannel : int { kAsfTx = 0, kAsfTy, kAsfTz, kAsfRx, kAsfRy, kAsfRz };

struct AsfBone {
  std::string name;
  int parent = -1;          // index into AsfSkeleton::bones, -1: hangs from the root
  mocap::Vec3 direction{};  // unit, rest pose, world frame
  double length = 0.0;      // metres
  mocap::Mat3 axis{};       // C_b
  std::vector<int> dofs;    // kAsfRx..kAsfRz in the listed order (the AMC value order)
};

struct AsfSkeleton {
  std::string source;  // ASF path
  double metres_per_unit = 0.0254 / 0.45;
  double radians_per_angle_unit = mocap::kDegToRad;
  std::vector<int> root_order;  // AsfChannel codes of the root's AMC values, in order
  mocap::Mat3 root_axis{};      // C_root from `orientation` in the `axis` order
  mocap::Vec3 root_position{};  // metres, used for translations missing from `order`
  std::vector<AsfBone> bones;   // depth-first from the root; parents before children

  // Index of the bone called `name`, or -1 (the root is not a bone).
  int BoneIndex(std::string_view name) const;
};

// Parses an ASF file; throws std::runtime_error("<path>:<line>: <reason>") on a missing,
// truncated or malformed file (unknown hierarchy names, bones missing from the hierarchy,
// translation or length dofs on bones, which this reader does not support).
AsfSkeleton ReadAsf(const std::string& asf_path);

}  // namespace dip
