#include <cmath>
#include <unordered_set>

#include "dip/mocap/bvh.h"
#include "dip/mocap/mocap_text.h"

namespace dip {
namespace {

using mocap::EqualsNoCase;
using mocap::Mat3;
using mocap::Quote;
using mocap::Vec3;

constexpr int kMaxDepth = 256;  // nesting limit, so a hostile file cannot exhaust the stack

// Channel codes: 0..2 X/Y/Z position, 3..5 X/Y/Z rotation.
int ChannelCode(std::string_view token) {
  static constexpr const char* kNames[] = {"Xposition", "Yposition", "Zposition",
                                           "Xrotation", "Yrotation", "Zrotation"};
  for (int i = 0; i < 6; ++i) {
    if (EqualsNoCase(token, kNames[i])) return i;
  }
  return -1;
}

struct BvhJoint {
  std::string name;
  int parent = -1;
  Vec3 offset{};
  bool has_offset = false;
  Vec3 end_site{};
  bool has_end_site = false;
  std::vector<int> channels;
  int first_channel = 0;  // index of its first value in a frame line
};

// Blank-separated tokens across lines, with the line number of the last token.
class TokenCursor {
 public:
  explicit TokenCursor(std::string_view text) : lines_(text) {}
  bool Next(std::string_view* token) {
    while (index_ >= tokens_.size()) {
      std::string_view line;
      if (!lines_.Next(&line)) return false;
      mocap::SplitBlanks(line, &tokens_);
      index_ = 0;
    }
    *token = tokens_[index_++];
    return true;
  }
  int Line() const { return lines_.LineNumber(); }
  bool LineDone() const { return index_ >= tokens_.size(); }
  // The lines after the current one.
  mocap::LineReader& Lines() { return lines_; }

 private:
  mocap::LineReader lines_;
  std::vector<std::string_view> tokens_;
  size_t index_ = 0;
};

class BvhParser {
 public:
  BvhParser(std::string path, double scale) : path_(std::move(path)), scale_(scale) {}

  MocapMotion Parse(double fps_override) {
    const std::string text = mocap::ReadFileBytes(path_);
    TokenCursor cursor(text);
    cursor_ = &cursor;
    Expect("HIERARCHY");
    Expect("ROOT");
    ParseJoint(-1, 0);
    std::string_view token = NextToken("MOTION");
    if (EqualsNoCase(token, "ROOT")) Fail("more than one ROOT is not supported");
    if (!EqualsNoCase(token, "MOTION")) Fail("expected 'MOTION', found '" + Quote(token) + "'");
    Expect("Frames:");
    const long frames = Integer("a frame count");
    if (frames < 0) Fail("negative frame count");
    Expect("Frame");
    Expect("Time:");
    const double frame_time = Number("a frame time");
    if (!cursor.LineDone()) Fail("unexpected text after the frame time");
    double fps = fps_override;
    if (!(fps_override > 0.0)) {
      if (!(frame_time > 0.0)) Fail("Frame Time must be positive");
      fps = 1.0 / frame_time;
      if (std::abs(fps - std::round(fps)) < 0.01) fps = std::round(fps);
    }
    const std::vector<double> values = ReadFrames(cursor.Lines(), frames);
    return Build(values, static_cast<int>(frames), fps);
  }

 private:
  [[noreturn]] void Fail(const std::string& reason) const { mocap::ThrowAt(path_, cursor_->Line(), reason); }

  std::string_view NextToken(const char* what) {
    std::string_view token;
    if (!cursor_->Next(&token)) {
      Fail(std::string("file ends where ") + what + " was expected (truncated?)");
    }
    return token;
  }

  void Expect(const char* word) {
    const std::string_view token = NextToken(word);
    if (!EqualsNoCase(token, word)) {
      Fail(std::string("expected '") + word + "', found '" + Quote(token) + "'");
    }
  }

  // The token is read before the line number is taken (argument order is unspecified).
  double Number(const char* what = "a number") {
    const std::string_view token = NextToken(what);
    return mocap::ParseNumber(token, path_, cursor_->Line());
  }

  long Integer(const char* what) {
    const std::string_view token = NextToken(what);
    return mocap::ParseInteger(token, path_, cursor_->Line());
  }

  void ParseJoint(int parent, int depth) {
    if (depth > kMaxDepth) Fail("hierarchy nested deeper than " + std::to_string(kMaxDepth));
    const std::string name(NextToken("a joint name"));
    if (name == "{" || name == "}") Fail("joint without a name");
    if (!names_.insert(name).second) Fail("joint name '" + Quote(name) + "' used twice");
    const int index = static_cast<int>(joints_.size());
    joints_.push_back(BvhJoint{});
    joints_[index].name = name;
    joints_[index].parent = parent;
    Expect("{");
    while (true) {
      const std::string_view token = NextToken("'}'");
      if (token == "}") break;
      if (EqualsNoCase(token, "OFFSET")) {
        if (joints_[index].has_offset) Fail("joint '" + name + "' has two OFFSETs");
        for (double& v : joints_[index].offset) v = Number();
        joints_[index].has_offset = true;
      } else if (EqualsNoCase(token, "CHANNELS")) {
        ParseChannels(index);
      } else if (EqualsNoCase(token, "JOINT")) {
        ParseJoint(index, depth + 1);
      } else if (EqualsNoCase(token, "End")) {
        Expect("Site");
        Expect("{");
        Expect("OFFSET");
        Vec3 end{};
        for (double& v : end) v = Number();
        Expect("}");
        if (!joints_[index].has_end_site) joints_[index].end_site = end;
        joints_[index].has_end_site = true;
      } else {
        Fail("unexpected '" + Quote(token) + "' in joint '" + name + "'");
      }
    }
    if (!joints_[index].has_offset) Fail("joint '" + name + "' has no OFFSET");
  }

  void ParseChannels(int index) {
    BvhJoint& joint = joints_[index];
    if (!joint.channels.empty()) Fail("joint '" + joint.name + "' has two CHANNELS lines");
    const long count = Integer("a channel count");
    if (count < 0 || count > 6) Fail("channel count must be 0 to 6, found " + std::to_string(count));
    joint.first_channel = num_channels_;
    for (long i = 0; i < count; ++i) {
      const std::string_view token = NextToken("a channel name");
      const int code = ChannelCode(token);
      if (code < 0) Fail("unknown channel '" + Quote(token) + "'");
      for (int c : joint.channels) {
        if (c == code) Fail("channel '" + Quote(token) + "' listed twice");
      }
      joint.channels.push_back(code);
    }
    num_channels_ += static_cast<int>(count);
  }

  std::vector<double> ReadFrames(mocap::LineReader& lines, long frames) {
    std::vector<double> values;
    values.reserve(static_cast<size_t>(frames) * num_channels_);
    std::vector<std::string_view> tokens;
    std::string_view line;
    long read = 0;
    while (lines.Next(&line)) {
      mocap::SplitBlanks(line, &tokens);
      if (tokens.empty()) continue;
      const int number = lines.LineNumber();
      if (read == frames)
        mocap::ThrowAt(path_, number, "more frame lines than 'Frames: " + std::to_string(frames) + "'");
      if (static_cast<int>(tokens.size()) != num_channels_) {
        mocap::ThrowAt(path_, number,
                       "frame " + std::to_string(read + 1) + " has " + std::to_string(tokens.size()) +
                           " values, expected " + std::to_string(num_channels_));
      }
      for (std::string_view token : tokens) values.push_back(mocap::ParseNumber(token, path_, number));
      ++read;
    }
    if (read < frames) {
      mocap::ThrowAt(path_, lines.LineNumber(),
                     "file ends after " + std::to_string(read) + " of " + std::to_string(frames) +
                         " frames (truncated?)");
    }
    return values;
  }

  MocapMotion Build(const std::vector<double>& values, int frames, double fps) const {
    MocapMotion motion;
    motion.source = path_;
    motion.fps = fps;
    std::vector<Vec3> end_sites;
    for (const BvhJoint& joint : joints_) {
      MocapJoint out;
      out.name = joint.name;
      out.parent = joint.parent;
      out.offset = mocap::Scale(joint.offset, scale_);
      motion.joints.push_back(out);
      end_sites.push_back(mocap::Scale(joint.end_site, scale_));
    }
    SetBonesFromChildren(&motion, end_sites);
    const size_t n = joints_.size();
    motion.global_rot.assign(frames, std::vector<Mat3>(n));
    motion.global_pos.assign(frames, std::vector<Vec3>(n));
    for (int f = 0; f < frames; ++f) {
      const double* row = values.data() + static_cast<size_t>(f) * num_channels_;
      for (size_t j = 0; j < n; ++j) {
        const BvhJoint& joint = joints_[j];
        Vec3 t = motion.joints[j].offset;
        int axes[6];
        double radians[6];
        int count = 0;
        for (size_t c = 0; c < joint.channels.size(); ++c) {
          const double v = row[joint.first_channel + c];
          const int code = joint.channels[c];
          if (code < 3) {
            t[code] += v * scale_;
          } else {
            axes[count] = code - 3;
            radians[count++] = v * mocap::kDegToRad;
          }
        }
        const Mat3 local = mocap::EulerListedOrder(axes, radians, count);
        if (joint.parent < 0) {
          motion.global_rot[f][j] = local;
          motion.global_pos[f][j] = t;
        } else {
          const Mat3& parent_rot = motion.global_rot[f][joint.parent];
          motion.global_rot[f][j] = mocap::Mul(parent_rot, local);
          motion.global_pos[f][j] = mocap::Add(motion.global_pos[f][joint.parent], mocap::Mul(parent_rot, t));
        }
      }
    }
    return motion;
  }

  std::string path_;
  double scale_;
  TokenCursor* cursor_ = nullptr;
  std::vector<BvhJoint> joints_;  // file order: parents before children
  std::unordered_set<std::string> names_;
  int num_channels_ = 0;
};

}  // namespace

MocapMotion ReadBvh(const std::string& path, double fps_override, double scale_to_metres) {
  if (!(scale_to_metres > 0.0) || !std::isfinite(scale_to_metres)) {
    mocap::ThrowAt(path, 0, "scale_to_metres must be positive");
  }
  return BvhParser(path, scale_to_metres).Parse(fps_override);
}

}  // namespace dip
