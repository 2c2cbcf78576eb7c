// `dip view-data`: lists the prepared trials or exports one trial / one clip to BVH so the
// retargeting can be checked in Blender or any BVH viewer.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <torch/torch.h>

#include "app/cli/command_registry.h"
#include "dip/data/dataset_file.h"
#include "dip/data/motion_dataset.h"
#include "dip/export/bvh_export.h"
#include "dip/motion/pose_record.h"

namespace dipcli {
namespace {

struct ViewOptions {
  std::string dataset_dir = dip::DefaultDatasetDir();
  std::string trial;
  int clip = -1;
  std::string split = "train";
  std::string out;
  bool reverse = false;
};

int Run(const ViewOptions& o) {
  if (o.clip >= 0) {
    dip::ClipOptions co;
    co.split = o.split == "validation" ? dip::Split::kValidation : o.split == "all" ? dip::Split::kAll : dip::Split::kTrain;
    auto set = dip::LoadClips(o.dataset_dir, co);
    if (o.clip >= set.Size())
      throw std::runtime_error("clip " + std::to_string(o.clip) + " does not exist: the " + o.split +
                               " split has " + std::to_string(set.Size()) + " clips");
    if (o.out.empty()) throw std::runtime_error("--out FILE.bvh is needed to export a clip");
    dip::ExportBvh(o.out, set.poses[o.clip], dip::kMotionFps);
    std::cout << "clip " << o.clip << " of " << set.trials[o.clip] << " ("
              << dip::ActionName(static_cast<dip::Action>(set.labels[o.clip].item<int64_t>()))
              << ") -> " << o.out << "\n";
    return 0;
  }
  for (const auto& entry : std::filesystem::directory_iterator(o.dataset_dir)) {
    if (entry.path().extension() != ".safetensors") continue;
    const auto file = dip::ReadDatasetFile(entry.path().string());
    for (const auto& t : file.trials) {
      if (o.trial.empty()) {
        std::cout << t.name << "\t" << t.label << "\t" << t.pose.size(0) << " frames\t" << t.description << "\n";
        continue;
      }
      if (t.name != o.trial) continue;
      if (o.out.empty()) throw std::runtime_error("--out FILE.bvh is needed to export a trial");
      auto pose = o.reverse ? t.pose.flip(0) : t.pose;
      dip::ExportBvh(o.out, pose, dip::kMotionFps);
      std::cout << t.name << " (" << t.label << ", " << pose.size(0) << " frames at 40 fps) -> " << o.out << "\n";
      return 0;
    }
  }
  if (!o.trial.empty()) throw std::runtime_error("no trial named '" + o.trial + "' in " + o.dataset_dir);
  return 0;
}

const CommandRegistrar kView(
    "view-data", "List the prepared trials, or export a trial or a clip to BVH",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<ViewOptions>();
      sub.add_option("--data", o->dataset_dir, "Prepared dataset folder")->capture_default_str();
      sub.add_option("--trial", o->trial, "Trial name, e.g. cmu/16_15 (see the list)");
      sub.add_option("--clip", o->clip, "Index of a canonical 160-frame clip instead of a trial");
      sub.add_option("--split", o->split, "Split for --clip: train, validation or all")->capture_default_str();
      sub.add_flag("--reverse", o->reverse, "Export the trial played backwards");
      sub.add_option("--out", o->out, "Output .bvh file");
      return [o]() { return Run(*o); };
    });

}  // namespace
}  // namespace dipcli
