#include "dip/data/prepare_dataset.h"

#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "dip/body/forward_kinematics.h"
#include "dip/data/dataset_file.h"
#include "dip/data/motion_dataset.h"
#include "dip/data/retarget.h"
#include "dip/mocap/asf_amc.h"
#include "dip/mocap/bvh.h"
#include "dip/mocap/labels.h"
#include "dip/motion/pose_record.h"
#include "dip/motion/resample.h"

namespace dip {
namespace {

std::string TrialName(const MotionLabel& row) {
  const std::string stem = std::filesystem::path(row.file).stem().string();
  return (row.dataset == "HDM05" ? "hdm05/" : "cmu/") + stem;
}

std::string Licence(const std::string& dataset) {
  if (dataset == "HDM05")
    return "HDM05 (Mueller et al. 2007), CC BY-SA 3.0: data derived from it carries the same licence";
  return "CMU Graphics Lab Motion Capture Database (mocap.cs.cmu.edu): free for all uses; "
         "acknowledgement requested";
}

int64_t ClipCount(int64_t frames, int64_t s = kClipFrames, int64_t stride = 20) {
  return frames < s ? 0 : (frames - s) / stride + 1;
}

}  // namespace

std::string PrepareDataset(const PrepareOptions& options, const std::function<void(const std::string&)>& log) {
  const auto table = ReadLabels((std::filesystem::path(options.mocap_dir) / "labels.tsv").string());
  const auto rest = SkeletonRestJoints(torch::kDouble);
  std::map<std::string, DatasetFile> files;  // by dataset
  struct Tally { int trials = 0; double minutes = 0; int64_t train_clips = 0, val_clips = 0; };
  std::map<std::string, Tally> per_label;
  int dropped_short = 0;
  for (const auto& row : table.rows) {
    const auto t0 = std::chrono::steady_clock::now();
    MocapMotion motion = row.IsBvh() ? ReadBvh(table.Resolve(row.file), row.fps)
                                     : ReadAsfAmc(table.Resolve(row.skeleton), table.Resolve(row.file), row.fps);
    RetargetedMotion r = Retarget(motion, rest);
    Trial trial;
    trial.name = TrialName(row);
    trial.dataset = row.dataset.empty() ? "CMU" : row.dataset;
    trial.subject = row.subject;
    trial.label = row.label;
    trial.description = row.original_description;
    trial.source_file = row.file;
    trial.source_fps = row.fps;
    trial.reverse_augment = options.reverse_trials.count(trial.name) > 0;
    trial.pose = ResamplePose(r.pose, r.fps, kMotionFps).to(torch::kFloat);
    const int64_t frames = trial.pose.size(0);
    const bool val = options.validation_subjects.count(trial.subject) > 0;
    auto& tally = per_label[trial.label];
    tally.trials++;
    tally.minutes += frames / kMotionFps / 60.0;
    const int64_t clips = ClipCount(frames) * (trial.reverse_augment ? 2 : 1);
    (val ? tally.val_clips : tally.train_clips) += clips;
    if (clips == 0) dropped_short++;
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    char line[256];
    std::snprintf(line, sizeof(line), "%-44s %-10s %5lld frames @40  %3lld clips  leg x%.3f  floor %+.3f m  %s  %.0f ms",
                  trial.name.c_str(), trial.label.c_str(), static_cast<long long>(frames),
                  static_cast<long long>(clips), r.leg_scale, r.floor_shift, val ? "val" : "train", ms);
    log(line);
    auto& file = files[trial.dataset];
    file.licence = Licence(trial.dataset);
    file.trials.push_back(std::move(trial));
  }
  std::filesystem::create_directories(options.out_dir);
  nlohmann::json summary = {{"version", kDatasetVersion}, {"fps", kMotionFps},
                            {"clip_frames", kClipFrames}, {"clip_stride", 20},
                            {"source", "labels.tsv of the staged CMU/HDM05 mocap"}};
  summary["validation_subjects"] = options.validation_subjects;
  summary["reverse_trials"] = options.reverse_trials;
  nlohmann::json file_list = nlohmann::json::array();
  for (auto& [dataset, file] : files) {
    std::string name = dataset == "HDM05" ? "hdm05.safetensors" : "cmu.safetensors";
    WriteDatasetFile((std::filesystem::path(options.out_dir) / name).string(), file);
    file_list.push_back({{"file", name}, {"dataset", dataset}, {"trials", file.trials.size()},
                         {"licence", file.licence}});
  }
  summary["files"] = file_list;
  nlohmann::json labels = nlohmann::json::object();
  for (const auto& [label, t] : per_label)
    labels[label] = {{"trials", t.trials}, {"minutes", std::round(t.minutes * 100) / 100},
                     {"train_clips", t.train_clips}, {"validation_clips", t.val_clips}};
  summary["labels"] = labels;
  summary["trials_shorter_than_a_clip"] = dropped_short;
  const std::string text = summary.dump(2) + "\n";
  const auto path = (std::filesystem::path(options.out_dir) / "summary.json").string();
  {
    std::ofstream out(path + ".tmp");
    if (!out) throw std::runtime_error(path + ": cannot write");
    out << text;
  }
  std::filesystem::rename(path + ".tmp", path);
  return text;
}

}  // namespace dip
