// `dip info MODEL`: what a weights file (or a training checkpoint) holds: config,
// parameter counts, training steps, minutes and losses.
#include <CLI/CLI.hpp>

#include <iomanip>
#include <iostream>
#include <memory>

#include "app/cli/command_registry.h"
#include "dip/io/safetensors.h"
#include "dip/model/motion_prior.h"
#include "dip/train/checkpoint.h"

namespace dipcli {
namespace {

void PrintTraining(const nlohmann::json& t, const std::string& indent) {
  if (!t.is_object() || t.empty()) {
    std::cout << indent << "training: none recorded (untrained)\n";
    return;
  }
  std::cout << indent << "stage: " << t.value("stage", "?") << ", steps " << t.value("steps", 0)
            << ", " << std::fixed << std::setprecision(1) << t.value("minutes", 0.0) << " min on "
            << t.value("device", "?") << " (" << t.value("threads", 0) << " threads), batch " << t.value("batch", 0)
            << ", lr " << std::setprecision(6) << std::defaultfloat << t.value("lr", 0.0) << "\n";
  std::cout << indent << std::setprecision(4) << std::fixed << "loss: train " << t.value("train_loss", -1.0)
            << ", validation " << t.value("val_loss", -1.0) << "\n";
  if (t.contains("val_history") && !t["val_history"].empty()) {
    std::cout << indent << "validation history (step: loss):";
    const auto& h = t["val_history"];
    const size_t start = h.size() > 8 ? h.size() - 8 : 0;
    if (start > 0) std::cout << " ...";
    for (size_t i = start; i < h.size(); ++i) std::cout << " " << h[i][0] << ": " << h[i][1].get<double>();
    std::cout << "\n";
  }
  std::cout << indent << "augmentation: yaw +-" << std::setprecision(0) << t.value("max_yaw_degrees", 0.0)
            << " deg, velocity loss " << std::setprecision(2) << t.value("velocity_loss", 0.0) << "\n";
  if (t.contains("data")) std::cout << indent << "data: " << t["data"].dump() << "\n";
  if (t.contains("base")) {
    std::cout << indent << "base model training:\n";
    PrintTraining(t["base"], indent + "  ");
  }
}

int RunInfo(const std::string& path) {
  auto meta = dip::ReadSafetensors(path).metadata;
  std::unique_ptr<dip::MotionPrior> prior;
  std::string kind = "motion prior weights";
  if (meta.value("format", std::string()) == dip::kCheckpointFormat) {
    dip::CheckpointData data;
    prior = std::make_unique<dip::MotionPrior>(dip::LoadCheckpoint(path, &data));
    kind = "training checkpoint (step " + std::to_string(data.state.value("step", 0)) + ")";
  } else {
    prior = std::make_unique<dip::MotionPrior>(dip::MotionPrior::Load(path));
  }
  const auto& c = prior->Config();
  std::cout << path << ": " << kind << ", format version " << meta.value("version", -1) << "\n"
            << "config: " << c.Summary() << ", dropout " << c.dropout << ", condition dropout "
            << c.cond_dropout << ", T = " << c.diffusion_steps << "\n"
            << "parameters: " << prior->ParameterCount(dip::PriorPart::kBase) << " base";
  if (prior->HasControlNet()) std::cout << " + " << prior->ParameterCount(dip::PriorPart::kControlNet) << " ControlNet";
  else std::cout << " (no ControlNet branch)";
  std::cout << "\n";
  PrintTraining(prior->TrainingInfo(), "");
  return 0;
}

const CommandRegistrar kInfo("info", "Print a motion prior's config, size, training steps, minutes and losses",
                             [](CLI::App& sub) -> std::function<int()> {
                               auto path = std::make_shared<std::string>();
                               sub.add_option("model", *path, "Weights file (.safetensors)")->required();
                               return [path]() { return RunInfo(*path); };
                             });

}  // namespace
}  // namespace dipcli
