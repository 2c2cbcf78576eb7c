#include "dip/data/motion_dataset.h"

#include <torch/torch.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "dip/body/forward_kinematics.h"
#include "dip/data/dataset_file.h"
#include "dip/motion/canonical.h"
#include "dip/motion/mirror.h"
#include "dip/motion/pose_record.h"
#include "dip/motion/resample.h"

namespace dip {

std::string AssetDir() {
  if (const char* env = std::getenv("DIP_ASSETS"); env && *env) return env;
#ifdef DIP_DEFAULT_ASSET_DIR
  return DIP_DEFAULT_ASSET_DIR;
#else
  return "assets";
#endif
}

std::string DefaultDatasetDir() { return (std::filesystem::path(AssetDir()) / "data").string(); }

namespace {

struct Summary {
  std::vector<std::string> files;
  std::set<std::string> validation_subjects;
};

Summary ReadSummary(const std::string& dir) {
  const auto path = (std::filesystem::path(dir) / "summary.json").string();
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": missing (run dip prepare-data to build the dataset)");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": malformed JSON: " + e.what());
  }
  if (j.value("version", -1) != kDatasetVersion)
    throw std::runtime_error(path + ": dataset version " + std::to_string(j.value("version", -1)) +
                             ", expected " + std::to_string(kDatasetVersion));
  Summary s;
  try {
    for (const auto& f : j.at("files")) s.files.push_back(f.at("file").get<std::string>());
    for (const auto& v : j.at("validation_subjects")) s.validation_subjects.insert(v.get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": malformed summary: " + e.what());
  }
  return s;
}

}  // namespace

ClipSet LoadClips(const std::string& dataset_dir, const ClipOptions& options) {
  if (options.frames < 2 || options.stride < 1)
    throw std::invalid_argument("LoadClips: frames must be >= 2 and stride >= 1");
  const Summary summary = ReadSummary(dataset_dir);
  const auto rest = SkeletonRestJoints(torch::kDouble);
  std::vector<at::Tensor> clips;
  std::vector<int64_t> labels;
  ClipSet set;
  for (const auto& file_name : summary.files) {
    const auto file = ReadDatasetFile((std::filesystem::path(dataset_dir) / file_name).string());
    for (const auto& trial : file.trials) {
      const bool val = summary.validation_subjects.count(trial.subject) > 0;
      if ((options.split == Split::kTrain && val) || (options.split == Split::kValidation && !val)) continue;
      const auto action = static_cast<int64_t>(ParseAction(trial.label));
      std::vector<at::Tensor> versions = {trial.pose.to(torch::kDouble)};
      if (trial.reverse_augment) versions.push_back(versions[0].flip(0));
      for (const auto& version : versions)
        for (double speed : options.speeds) {
          auto motion = speed == 1.0 ? version : ResamplePose(version, kMotionFps, kMotionFps, speed);
          for (int64_t start = 0; start + options.frames <= motion.size(0); start += options.stride) {
            auto clip = Canonicalize(motion.narrow(0, start, options.frames), rest).pose;
            for (int m = 0; m < (options.mirror ? 2 : 1); ++m) {
              clips.push_back((m ? MirrorPose(clip) : clip).to(torch::kFloat));
              labels.push_back(action);
              set.trials.push_back(trial.name);
              set.subjects.push_back(trial.subject);
            }
          }
        }
    }
  }
  if (clips.empty())
    throw std::runtime_error(dataset_dir + ": no clips of " + std::to_string(options.frames) +
                             " frames in the requested split");
  set.poses = torch::stack(clips, 0);
  set.labels = torch::tensor(labels, torch::kLong);
  return set;
}

}  // namespace dip
