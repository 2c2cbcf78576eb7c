#include "dip/mocap/asf_amc.h"

#include <cmath>
#include <string_view>
#include <unordered_map>

#include "dip/mocap/mocap_text.h"

namespace dip {
namespace {

using mocap::Mat3;
using mocap::Vec3;

// The AMC values of all frames, one flat row of `width` numbers per frame: the root's
// values first, then each bone's dofs at `first[b]`.
struct AmcValues {
  int width = 0;
  std::vector<int> first;      // per bone: index of its first value in a row
  std::vector<double> values;  // frames * width, in file angle units and length units
  int frames = 0;
};

class AmcParser {
 public:
  AmcParser(const AsfSkeleton& skeleton, std::string path) : skeleton_(skeleton), path_(std::move(path)) {
    layout_.width = static_cast<int>(skeleton.root_order.size());
    for (const AsfBone& bone : skeleton.bones) {
      layout_.first.push_back(layout_.width);
      layout_.width += static_cast<int>(bone.dofs.size());
    }
    for (size_t b = 0; b < skeleton.bones.size(); ++b) {
      index_.emplace(skeleton.bones[b].name, static_cast<int>(b));
    }
    angle_unit_ = skeleton.radians_per_angle_unit;
  }

  AmcValues Parse() {
    const std::string text = mocap::ReadFileBytes(path_);
    mocap::LineReader reader(text);
    std::string_view line;
    std::vector<std::string_view> tokens;
    while (reader.Next(&line)) {
      line_ = reader.LineNumber();
      mocap::SplitBlanks(line, &tokens);
      if (tokens.empty() || tokens[0][0] == '#') continue;
      if (tokens[0][0] == ':') {
        Keyword(tokens[0]);
      } else if (tokens.size() == 1 && mocap::IsInteger(tokens[0])) {
        StartFrame(mocap::ParseInteger(tokens[0], path_, line_));
      } else {
        BoneValues(tokens);
      }
    }
    if (layout_.frames == 0) {
      line_ = reader.LineNumber();
      Fail("no frames");
    }
    CheckFrameHasData();
    return std::move(layout_);
  }

  double AngleUnit() const { return angle_unit_; }

 private:
  [[noreturn]] void Fail(const std::string& reason) const { mocap::ThrowAt(path_, line_, reason); }

  void Keyword(std::string_view keyword) {
    if (layout_.frames > 0) Fail("'" + mocap::Quote(keyword) + "' after the first frame");
    if (mocap::EqualsNoCase(keyword, ":DEGREES")) angle_unit_ = mocap::kDegToRad;
    if (mocap::EqualsNoCase(keyword, ":RADIANS")) angle_unit_ = 1.0;
    // :FULLY-SPECIFIED and others change nothing here.
  }

  void CheckFrameHasData() const {
    if (layout_.frames > 0 && bone_lines_ == 0) {
      mocap::ThrowAt(path_, frame_line_, "frame " + std::to_string(frame_number_) + " has no data");
    }
  }

  void StartFrame(long number) {
    CheckFrameHasData();
    if (layout_.frames > 0 && number != frame_number_ + 1) {
      Fail("frame number " + std::to_string(number) + " does not follow " + std::to_string(frame_number_));
    }
    frame_number_ = number;
    frame_line_ = line_;
    bone_lines_ = 0;
    ++layout_.frames;
    layout_.values.resize(layout_.values.size() + layout_.width, 0.0);
    seen_.assign(skeleton_.bones.size() + 1, false);
  }

  void BoneValues(const std::vector<std::string_view>& tokens) {
    const std::string_view name = tokens[0];
    if (layout_.frames == 0) Fail("bone data for '" + mocap::Quote(name) + "' before the first frame number");
    int slot = 0;  // 0 = root, 1 + b = bone b
    size_t expected = skeleton_.root_order.size();
    int first = 0;
    if (name != "root") {
      const auto it = index_.find(name);
      if (it == index_.end()) {
        Fail("unknown bone '" + mocap::Quote(name) + "' (not in " + skeleton_.source + ")");
      }
      slot = 1 + it->second;
      expected = skeleton_.bones[it->second].dofs.size();
      first = layout_.first[it->second];
    }
    if (seen_[slot])
      Fail("bone '" + mocap::Quote(name) + "' appears twice in frame " + std::to_string(frame_number_));
    seen_[slot] = true;
    ++bone_lines_;
    if (tokens.size() - 1 != expected) {
      Fail("bone '" + mocap::Quote(name) + "' expects " + std::to_string(expected) + " values, found " +
           std::to_string(tokens.size() - 1));
    }
    double* row = layout_.values.data() + static_cast<size_t>(layout_.frames - 1) * layout_.width;
    for (size_t i = 0; i < expected; ++i) row[first + i] = mocap::ParseNumber(tokens[1 + i], path_, line_);
  }

  const AsfSkeleton& skeleton_;
  std::string path_;
  std::unordered_map<std::string_view, int> index_;  // views into skeleton_.bones names
  AmcValues layout_;
  double angle_unit_ = mocap::kDegToRad;
  int line_ = 0;
  long frame_number_ = 0;
  int frame_line_ = 0;
  int bone_lines_ = 0;
  std::vector<bool> seen_;
};

// M = E(values in `channels` order), rotations only, first listed applied first.
Mat3 DofRotation(const std::vector<int>& channels, const double* values, double angle_unit) {
  int axes[6];
  double radians[6];
  int n = 0;
  for (size_t i = 0; i < channels.size() && n < 6; ++i) {
    if (channels[i] < kAsfRx) continue;
    axes[n] = channels[i] - kAsfRx;
    radians[n] = values[i] * angle_unit;
    ++n;
  }
  return mocap::EulerFirstAppliedFirst(axes, radians, n);
}

}  // namespace

std::vector<MocapJoint> AsfJoints(const AsfSkeleton& skeleton) {
  std::vector<MocapJoint> joints;
  MocapJoint root;
  root.name = "root";
  root.parent = -1;
  root.offset = skeleton.root_position;
  joints.push_back(root);
  for (const AsfBone& bone : skeleton.bones) {
    MocapJoint joint;
    joint.name = bone.name;
    joint.parent = bone.parent + 1;
    if (bone.parent >= 0) {
      const AsfBone& parent = skeleton.bones[bone.parent];
      joint.offset = mocap::Scale(parent.direction, parent.length);
    }
    joint.bone_dir = bone.direction;
    joint.bone_length = bone.length;
    joints.push_back(joint);
  }
  return joints;
}

MocapMotion ReadAmc(const AsfSkeleton& skeleton, const std::string& amc_path, double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps)) mocap::ThrowAt(amc_path, 0, "frame rate must be positive");
  AmcParser parser(skeleton, amc_path);
  const AmcValues amc = parser.Parse();
  const double angle_unit = parser.AngleUnit();

  MocapMotion motion;
  motion.source = amc_path;
  motion.fps = fps;
  motion.joints = AsfJoints(skeleton);
  const size_t num_joints = motion.joints.size();
  motion.global_rot.assign(amc.frames, std::vector<Mat3>(num_joints));
  motion.global_pos.assign(amc.frames, std::vector<Vec3>(num_joints));

  std::vector<Mat3> local_axis(skeleton.bones.size());  // C_b^-1
  for (size_t b = 0; b < skeleton.bones.size(); ++b) local_axis[b] = mocap::Transpose(skeleton.bones[b].axis);
  const Mat3 root_axis_inv = mocap::Transpose(skeleton.root_axis);

  for (int f = 0; f < amc.frames; ++f) {
    const double* row = amc.values.data() + static_cast<size_t>(f) * amc.width;
    std::vector<Mat3>& rot = motion.global_rot[f];
    std::vector<Vec3>& pos = motion.global_pos[f];
    // Root: translations replace the ASF `position` component they name.
    Vec3 root_pos = skeleton.root_position;
    for (size_t i = 0; i < skeleton.root_order.size(); ++i) {
      if (skeleton.root_order[i] < kAsfRx)
        root_pos[skeleton.root_order[i]] = row[i] * skeleton.metres_per_unit;
    }
    pos[0] = root_pos;
    rot[0] = mocap::Mul(mocap::Mul(skeleton.root_axis, DofRotation(skeleton.root_order, row, angle_unit)),
                        root_axis_inv);
    for (size_t b = 0; b < skeleton.bones.size(); ++b) {
      const AsfBone& bone = skeleton.bones[b];
      const size_t j = b + 1;
      const int parent = motion.joints[j].parent;
      const Mat3 local = mocap::Mul(
          mocap::Mul(bone.axis, DofRotation(bone.dofs, row + amc.first[b], angle_unit)), local_axis[b]);
      rot[j] = mocap::Mul(rot[parent], local);
      pos[j] = mocap::Add(pos[parent], mocap::Mul(rot[parent], motion.joints[j].offset));
    }
  }
  return motion;
}

MocapMotion ReadAsfAmc(const std::string& asf_path, const std::string& amc_path, double fps) {
  return ReadAmc(ReadAsf(asf_path), amc_path, fps);
}

}  // namespace dip
