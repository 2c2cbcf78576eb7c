#pragma once
// The motion label table (/work/shared/data/mocap/labels.tsv format): tab-separated with
// a header row; columns are found by header name, in any order. Required: file, subject,
// trial, label, original_description, fps. Optional: dataset, skeleton, frames,
// duration_s (defaults: empty, empty, -1, -1). Paths are relative to the table's folder.
#include <string>
#include <vector>

namespace dip {

struct MotionLabel {
  std::string file;                  // e.g. "cmu/amc/16_15.amc" or "cmu_bvh/75_18.bvh"
  std::string subject;               // CMU subject number or HDM05 actor code, as written
  std::string trial;                 // as written, e.g. "01"
  std::string label;                 // "locomotion", "sit", "lie", ...
  std::string original_description;  // CMU description or HDM05 class name
  double fps = 0.0;                  // the motion's true frame rate (> 0)
  std::string dataset;               // "CMU", "HDM05"
  std::string skeleton;              // ASF path for AMC rows; "(bvh header)" for BVH rows
  int frames = -1;                   // -1 when the column is absent
  double duration_s = -1.0;          // -1 when the column is absent

  bool IsBvh() const;  // the file ends in .bvh (any case)
};

struct LabelTable {
  std::string source;    // the table's path
  std::string base_dir;  // its folder: `file` and `skeleton` are relative to it
  std::vector<MotionLabel> rows;

  // base_dir joined with a relative path from the table (absolute paths are kept).
  std::string Resolve(const std::string& relative) const;
};

// Throws std::runtime_error("<path>:<line>: <reason>") for a missing file, a missing or
// repeated column, a row with the wrong number of fields, an empty file or label, or a
// non-numeric / non-positive fps, frames or duration_s.
LabelTable ReadLabels(const std::string& path);

}  // namespace dip
