// BVH export (bvh.h): channels Zrotation Xrotation Yrotation, 6 decimals, atomic rename.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "dip/mocap/bvh.h"

namespace dip {
namespace {

void AppendNumber(std::string* out, double v) {
  char buffer[64];
  const int n = std::snprintf(buffer, sizeof(buffer), "%.6f", v);
  out->append(buffer, static_cast<size_t>(n));
}

void AppendVec3(std::string* out, const mocap::Vec3& v) {
  for (int i = 0; i < 3; ++i) {
    if (i > 0) out->push_back(' ');
    AppendNumber(out, v[i]);
  }
}

class HierarchyWriter {
 public:
  explicit HierarchyWriter(const BvhClip& clip) : clip_(clip), children_(clip.names.size()) {
    for (size_t j = 1; j < clip.names.size(); ++j) children_[clip.parents[j]].push_back(static_cast<int>(j));
  }

  // Appends the hierarchy of joint 0 and returns the joints in written order.
  std::vector<int> Write(std::string* out) {
    WriteJoint(0, 0, out);
    return order_;
  }

 private:
  void WriteJoint(int j, int depth, std::string* out) {
    order_.push_back(j);
    const std::string indent(depth, '\t');
    *out += indent + (j == 0 ? "ROOT " : "JOINT ") + clip_.names[j] + "\n" + indent + "{\n";
    *out += indent + "\tOFFSET ";
    AppendVec3(out, clip_.offsets[j]);
    *out += "\n" + indent + "\tCHANNELS ";
    *out += j == 0 ? "6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                   : "3 Zrotation Xrotation Yrotation\n";
    for (int c : children_[j]) WriteJoint(c, depth + 1, out);
    if (children_[j].empty()) {
      const mocap::Vec3 end = clip_.end_sites.empty() ? mocap::Vec3{0, 0, 0} : clip_.end_sites[j];
      *out += indent + "\tEnd Site\n" + indent + "\t{\n" + indent + "\t\tOFFSET ";
      AppendVec3(out, end);
      *out += "\n" + indent + "\t}\n";
    }
    *out += indent + "}\n";
  }

  const BvhClip& clip_;
  std::vector<std::vector<int>> children_;
  std::vector<int> order_;
};

}  // namespace

void WriteBvh(const std::string& path, const BvhClip& clip) {
  CheckBvhClip(clip, path);
  std::string text = "HIERARCHY\n";
  const std::vector<int> order = HierarchyWriter(clip).Write(&text);
  char header[128];
  std::snprintf(header, sizeof(header), "MOTION\nFrames: %d\nFrame Time: %.9g\n", clip.NumFrames(),
                1.0 / clip.fps);
  text += header;
  for (int f = 0; f < clip.NumFrames(); ++f) {
    AppendVec3(&text, clip.root_position[f]);
    for (int j : order) {
      const mocap::Vec3 zxy = mocap::MatrixToEulerZxy(clip.local_rot[f][j]);
      text.push_back(' ');
      AppendVec3(&text, mocap::Scale(zxy, 180.0 / mocap::kPi));
    }
    text.push_back('\n');
  }

  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ": cannot open for writing");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw std::runtime_error(tmp + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error(path + ": cannot rename " + tmp + " into place: " + reason);
  }
}

}  // namespace dip
