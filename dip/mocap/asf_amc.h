#pragma once
// Acclaim AMC motion reader on top of an ASF skeleton (asf_skeleton.h).
//
// Per frame, with C_b the bone's axis matrix and M_b = E(AMC values in the `dof` order,
// first listed applied first), the standard Acclaim composition in column vectors:
//   root:    R_root = C_root M_root C_root^-1, position = (TX, TY, TZ)
//   bone b:  R_b = R_parent C_b M_b C_b^-1
//            end_b = start_b + R_b (direction_b length_b), start_b = end of the parent
//            (the root position for bones that hang from the root)
// R_b is the GLOBAL rotation of MocapMotion (mocap_motion.h): the identity when all values
// are zero, so the rest pose has every bone along its ASF `direction`.
//
// The returned MocapMotion has joint 0 = "root" and joint 1 + b = skeleton.bones[b],
// each placed at its bone's start. Tolerated: CRLF/LF/CR line endings, Latin-1 bytes in
// comments, '#' comments, :FULLY-SPECIFIED, :DEGREES/:RADIANS (override the ASF angle
// unit), bones left out of a frame (their values are zero), angles beyond +-360 degrees,
// any first frame number. Errors ("<path>:<line>: <reason>"): unknown bone, a bone twice
// in one frame, a wrong number of values, non-numeric values, non-consecutive frame
// numbers, a frame without data, no frames at all.
#include <string>

#include "dip/mocap/asf_skeleton.h"
#include "dip/mocap/mocap_motion.h"

namespace dip {

// The joints of `skeleton` as MocapMotion joints (no frames yet); see above.
std::vector<MocapJoint> AsfJoints(const AsfSkeleton& skeleton);

// `fps` comes from the caller (labels.tsv): AMC files do not store their frame rate.
MocapMotion ReadAmc(const AsfSkeleton& skeleton, const std::string& amc_path, double fps);
MocapMotion ReadAsfAmc(const std::string& asf_path, const std::string& amc_path, double fps);

}  // namespace dip
