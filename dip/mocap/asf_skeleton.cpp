#include "dip/mocap/asf_skeleton.h"

#include <array>
#include <cmath>
#include <map>

#include "dip/mocap/mocap_text.h"

namespace dip {
namespace {

using mocap::EqualsNoCase;
using mocap::ParseNumber;
using mocap::Quote;
using mocap::ThrowAt;

enum class Section { kNone, kUnits, kRoot, kBonedata, kHierarchy, kOther };

// A bone as written; units are applied once the whole file is read.
struct RawBone {
  std::string name;
  int line = 0;  // line of its `begin`
  bool has_direction = false, has_length = false;
  mocap::Vec3 direction{};
  double length = 0.0;
  std::array<double, 3> axis_angles{};
  std::array<int, 3> axis_order{0, 1, 2};
  std::vector<int> dofs;
};

struct HierarchyLine {
  int line = 0;
  std::string parent;
  std::vector<std::string> children;
};

// "XYZ", "zyx", ...: a permutation of the three axes.
std::array<int, 3> ParseAxisOrder(std::string_view token, const std::string& path, int line) {
  std::array<int, 3> order{};
  bool seen[3] = {false, false, false};
  bool ok = token.size() == 3;
  for (size_t i = 0; ok && i < 3; ++i) {
    const char c = static_cast<char>(token[i] | 0x20);
    const int axis = c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1;
    ok = axis >= 0 && !seen[axis];
    if (ok) {
      seen[axis] = true;
      order[i] = axis;
    }
  }
  if (!ok) ThrowAt(path, line, "expected an axis order such as XYZ, found '" + Quote(token) + "'");
  return order;
}

// "tx".."rz" (any case) -> AsfChannel, "l" -> -2, anything else -> -1.
int ChannelCode(std::string_view token) {
  static constexpr const char* kNames[] = {"tx", "ty", "tz", "rx", "ry", "rz"};
  for (int i = 0; i < 6; ++i) {
    if (EqualsNoCase(token, kNames[i])) return i;
  }
  return EqualsNoCase(token, "l") ? -2 : -1;
}

mocap::Vec3 ParseVec3(const std::vector<std::string_view>& tokens, const std::string& path, int line) {
  if (tokens.size() < 4) ThrowAt(path, line, "'" + Quote(tokens[0]) + "' needs 3 numbers");
  return {ParseNumber(tokens[1], path, line), ParseNumber(tokens[2], path, line),
          ParseNumber(tokens[3], path, line)};
}

class AsfParser {
 public:
  explicit AsfParser(std::string path) : path_(std::move(path)) {}

  AsfSkeleton Parse() {
    const std::string text = mocap::ReadFileBytes(path_);
    mocap::LineReader reader(text);
    std::string_view line;
    std::vector<std::string_view> tokens;
    while (reader.Next(&line)) {
      line_ = reader.LineNumber();
      mocap::SplitBlanks(line, &tokens);
      if (tokens.empty() || tokens[0][0] == '#') continue;
      if (tokens[0][0] == ':') {
        StartSection(tokens[0]);
        continue;
      }
      switch (section_) {
        case Section::kNone: Fail("unexpected '" + Quote(tokens[0]) + "' before the first section");
        case Section::kUnits: UnitsLine(tokens); break;
        case Section::kRoot: RootLine(tokens); break;
        case Section::kBonedata: BoneLine(tokens); break;
        case Section::kHierarchy: HierarchyEntry(tokens); break;
        case Section::kOther: break;
      }
    }
    line_ = reader.LineNumber();
    if (in_bone_) Fail("file ends inside the block of bone '" + bone_.name + "' (truncated?)");
    if (in_hierarchy_) Fail("file ends inside the :hierarchy block (truncated?)");
    return Finish();
  }

 private:
  [[noreturn]] void Fail(const std::string& reason) const { ThrowAt(path_, line_, reason); }

  void StartSection(std::string_view keyword) {
    if (in_bone_) Fail("bone block not closed before '" + Quote(keyword) + "'");
    if (in_hierarchy_) Fail(":hierarchy block not closed before '" + Quote(keyword) + "'");
    if (EqualsNoCase(keyword, ":units")) {
      section_ = Section::kUnits;
    } else if (EqualsNoCase(keyword, ":root")) {
      section_ = Section::kRoot;
      seen_root_ = true;
    } else if (EqualsNoCase(keyword, ":bonedata")) {
      section_ = Section::kBonedata;
      seen_bonedata_ = true;
    } else if (EqualsNoCase(keyword, ":hierarchy")) {
      section_ = Section::kHierarchy;
      seen_hierarchy_ = true;
    } else {
      section_ = Section::kOther;  // :version, :name, :documentation, :skin ...
    }
  }

  void UnitsLine(const std::vector<std::string_view>& t) {
    if (EqualsNoCase(t[0], "length")) {
      if (t.size() < 2) Fail("'length' needs a value");
      const double value = ParseNumber(t[1], path_, line_);
      if (value <= 0.0) Fail("length unit must be positive");
      length_unit_ = value;
    } else if (EqualsNoCase(t[0], "angle")) {
      if (t.size() < 2) Fail("'angle' needs deg or rad");
      if (EqualsNoCase(t[1], "deg")) {
        angle_unit_ = mocap::kDegToRad;
      } else if (EqualsNoCase(t[1], "rad")) {
        angle_unit_ = 1.0;
      } else {
        Fail("angle unit must be deg or rad, found '" + Quote(t[1]) + "'");
      }
    }  // mass and others do not matter here
  }

  void RootLine(const std::vector<std::string_view>& t) {
    if (EqualsNoCase(t[0], "order")) {
      root_order_.clear();
      for (size_t i = 1; i < t.size(); ++i) {
        const int code = ChannelCode(t[i]);
        if (code < 0) Fail("unknown root channel '" + Quote(t[i]) + "'");
        for (int c : root_order_) {
          if (c == code) Fail("root channel '" + Quote(t[i]) + "' listed twice");
        }
        root_order_.push_back(code);
      }
      has_root_order_ = true;
    } else if (EqualsNoCase(t[0], "axis")) {
      if (t.size() < 2) Fail("'axis' needs an order such as XYZ");
      root_axis_order_ = ParseAxisOrder(t[1], path_, line_);
    } else if (EqualsNoCase(t[0], "position")) {
      root_position_ = ParseVec3(t, path_, line_);
    } else if (EqualsNoCase(t[0], "orientation")) {
      root_orientation_ = ParseVec3(t, path_, line_);
    }
  }

  void BoneLine(const std::vector<std::string_view>& t) {
    if (EqualsNoCase(t[0], "begin")) {
      if (in_bone_) Fail("'begin' inside the block of bone '" + bone_.name + "'");
      in_bone_ = true;
      bone_ = RawBone{};
      bone_.line = line_;
      return;
    }
    if (!in_bone_) Fail("expected 'begin', found '" + Quote(t[0]) + "'");
    if (EqualsNoCase(t[0], "end")) {
      EndBone();
    } else if (EqualsNoCase(t[0], "name")) {
      if (t.size() < 2) Fail("'name' needs a value");
      bone_.name = std::string(t[1]);
    } else if (EqualsNoCase(t[0], "direction")) {
      bone_.direction = ParseVec3(t, path_, line_);
      bone_.has_direction = true;
    } else if (EqualsNoCase(t[0], "length")) {
      if (t.size() < 2) Fail("'length' needs a value");
      bone_.length = ParseNumber(t[1], path_, line_);
      if (bone_.length < 0.0) Fail("bone length must not be negative");
      bone_.has_length = true;
    } else if (EqualsNoCase(t[0], "axis")) {
      if (t.size() < 5) Fail("'axis' needs 3 angles and an order such as XYZ");
      for (int i = 0; i < 3; ++i) bone_.axis_angles[i] = ParseNumber(t[1 + i], path_, line_);
      bone_.axis_order = ParseAxisOrder(t[4], path_, line_);
    } else if (EqualsNoCase(t[0], "dof")) {
      bone_.dofs.clear();
      for (size_t i = 1; i < t.size(); ++i) {
        const int code = ChannelCode(t[i]);
        if (code < 0 && code != -2) Fail("unknown dof '" + Quote(t[i]) + "'");
        if (code < kAsfRx) {
          Fail("dof '" + Quote(t[i]) + "' of bone '" + bone_.name + "' is not supported (rotations only)");
        }
        for (int c : bone_.dofs) {
          if (c == code) Fail("dof '" + Quote(t[i]) + "' listed twice");
        }
        bone_.dofs.push_back(code);
      }
    }  // id, limits and their '(' continuation lines, bodymass, cofmass: not needed
  }

  void EndBone() {
    if (bone_.name.empty()) Fail("bone block without a name");
    if (bone_.name == "root") Fail("a bone may not be called 'root'");
    if (!bone_.has_direction) Fail("bone '" + bone_.name + "' has no direction");
    if (!bone_.has_length) Fail("bone '" + bone_.name + "' has no length");
    if (mocap::Norm(bone_.direction) < 1e-12 && bone_.length > 0.0) {
      Fail("bone '" + bone_.name + "' has a zero direction");
    }
    if (bone_index_.count(bone_.name) > 0) Fail("bone '" + bone_.name + "' defined twice");
    bone_index_[bone_.name] = static_cast<int>(raw_.size());
    raw_.push_back(bone_);
    in_bone_ = false;
  }

  void HierarchyEntry(const std::vector<std::string_view>& t) {
    if (EqualsNoCase(t[0], "begin")) {
      if (in_hierarchy_) Fail("'begin' inside the :hierarchy block");
      in_hierarchy_ = true;
      return;
    }
    if (EqualsNoCase(t[0], "end")) {
      if (!in_hierarchy_) Fail("'end' without 'begin' in :hierarchy");
      in_hierarchy_ = false;
      return;
    }
    if (!in_hierarchy_) Fail("expected 'begin' in :hierarchy, found '" + Quote(t[0]) + "'");
    HierarchyLine entry;
    entry.line = line_;
    entry.parent = std::string(t[0]);
    for (size_t i = 1; i < t.size(); ++i) entry.children.emplace_back(t[i]);
    hierarchy_.push_back(std::move(entry));
  }

  AsfSkeleton Finish() {
    if (!seen_root_) Fail("no :root section");
    if (!has_root_order_) Fail(":root has no 'order'");
    if (!seen_bonedata_ || raw_.empty()) Fail("no bones in :bonedata");
    if (!seen_hierarchy_) Fail("no :hierarchy section");

    // Resolve the hierarchy: every bone has exactly one parent, "root" or a bone.
    std::vector<int> parent_of(raw_.size(), -2);  // -2: no parent yet, -1: the root
    std::map<int, std::vector<int>> children;     // parent (-1 root) -> children in order
    for (const HierarchyLine& entry : hierarchy_) {
      line_ = entry.line;
      int parent = -1;
      if (entry.parent != "root") {
        auto it = bone_index_.find(entry.parent);
        if (it == bone_index_.end()) Fail("unknown bone '" + Quote(entry.parent) + "' in :hierarchy");
        parent = it->second;
      }
      for (const std::string& name : entry.children) {
        auto it = bone_index_.find(name);
        if (it == bone_index_.end()) Fail("unknown bone '" + Quote(name) + "' in :hierarchy");
        if (parent_of[it->second] != -2) Fail("bone '" + name + "' has two parents in :hierarchy");
        parent_of[it->second] = parent;
        children[parent].push_back(it->second);
      }
    }

    AsfSkeleton skeleton;
    skeleton.source = path_;
    skeleton.metres_per_unit = 0.0254 / length_unit_;
    skeleton.radians_per_angle_unit = angle_unit_;
    skeleton.root_order = root_order_;
    const mocap::Vec3 orientation = mocap::Scale(root_orientation_, angle_unit_);
    skeleton.root_axis = mocap::EulerFirstAppliedFirst(root_axis_order_.data(), orientation.data(), 3);
    skeleton.root_position = mocap::Scale(root_position_, skeleton.metres_per_unit);

    // Depth-first from the root so that parents come before children.
    std::vector<int> new_index(raw_.size(), -1);
    std::vector<std::pair<int, int>> stack;  // (raw bone, parent in the new order)
    const auto push_children = [&](int raw_parent, int new_parent) {
      auto it = children.find(raw_parent);
      if (it == children.end()) return;
      for (auto c = it->second.rbegin(); c != it->second.rend(); ++c) stack.emplace_back(*c, new_parent);
    };
    push_children(-1, -1);
    while (!stack.empty()) {
      const auto [raw_bone, new_parent] = stack.back();
      stack.pop_back();
      const RawBone& raw = raw_[raw_bone];
      AsfBone bone;
      bone.name = raw.name;
      bone.parent = new_parent;
      const double norm = mocap::Norm(raw.direction);
      bone.direction = norm > 0.0 ? mocap::Scale(raw.direction, 1.0 / norm) : raw.direction;
      bone.length = raw.length * skeleton.metres_per_unit;
      const mocap::Vec3 angles =
          mocap::Scale(mocap::Vec3{raw.axis_angles[0], raw.axis_angles[1], raw.axis_angles[2]}, angle_unit_);
      bone.axis = mocap::EulerFirstAppliedFirst(raw.axis_order.data(), angles.data(), 3);
      bone.dofs = raw.dofs;
      new_index[raw_bone] = static_cast<int>(skeleton.bones.size());
      skeleton.bones.push_back(std::move(bone));
      push_children(raw_bone, new_index[raw_bone]);
    }
    for (size_t b = 0; b < raw_.size(); ++b) {
      if (new_index[b] < 0) {
        line_ = raw_[b].line;
        Fail("bone '" + raw_[b].name + "' is not connected to the root in :hierarchy");
      }
    }
    return skeleton;
  }

  std::string path_;
  int line_ = 0;
  Section section_ = Section::kNone;
  bool seen_root_ = false, seen_bonedata_ = false, seen_hierarchy_ = false;
  bool has_root_order_ = false;
  double length_unit_ = 1.0;              // `length` of :units (1/length inch per unit)
  double angle_unit_ = mocap::kDegToRad;  // radians per file angle unit
  std::vector<int> root_order_;
  std::array<int, 3> root_axis_order_{0, 1, 2};
  mocap::Vec3 root_position_{}, root_orientation_{};
  bool in_bone_ = false, in_hierarchy_ = false;
  RawBone bone_;
  std::vector<RawBone> raw_;
  std::map<std::string, int> bone_index_;
  std::vector<HierarchyLine> hierarchy_;
};

}  // namespace

int AsfSkeleton::BoneIndex(std::string_view name) const {
  for (size_t b = 0; b < bones.size(); ++b) {
    if (bones[b].name == name) return static_cast<int>(b);
  }
  return -1;
}

AsfSkeleton ReadAsf(const std::string& asf_path) { return AsfParser(asf_path).Parse(); }

}  // namespace dip
