#pragma once
// The prepared dataset on disk: one safetensors file per source dataset (so that HDM05's
// CC BY-SA motion stays separable from CMU's), each holding the retargeted trials at 40 fps
// as [F, 69] float32 pose records in world coordinates (z up, soles on z = 0), plus a JSON
// description of each trial in the metadata.
#include <ATen/core/Tensor.h>

#include <string>
#include <vector>

namespace dip {

constexpr int kDatasetVersion = 1;

struct Trial {
  std::string name;        // e.g. "cmu/16_15", "hdm05/HDM_bd_lieDownFloor_001_120"
  std::string dataset;     // "CMU", "HDM05"
  std::string subject;     // CMU subject number or HDM05 actor
  std::string label;       // "locomotion", "sit", "lie"
  std::string description; // the source's description
  std::string source_file; // relative to the mocap folder
  double source_fps = 0;
  bool reverse_augment = false;  // also use the trial played backwards (e.g. get-up -> sit-down)
  at::Tensor pose;         // [F, 69] float32 at 40 fps
};

struct DatasetFile {
  std::string path;
  std::string licence;     // e.g. "CMU: free for all uses" or "CC BY-SA 3.0 (HDM05)"
  std::vector<Trial> trials;
};

void WriteDatasetFile(const std::string& path, const DatasetFile& file);
// Throws std::runtime_error naming the file for a missing, truncated, malformed or
// other-version file.
DatasetFile ReadDatasetFile(const std::string& path);

}  // namespace dip
