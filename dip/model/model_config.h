#pragma once
// Hyper-parameters of the motion prior (section 3.3), stored inside every weights file.
#include <nlohmann/json.hpp>

#include <string>

namespace dip {

struct ModelConfig {
  // Defaults: the size chosen by measurement (docs/model.md): a guided step fits 30 ms
  // on one thread and a training step costs about a second at batch 64.
  int layers = 6;             // transformer encoder layers (the ControlNet copies all of them)
  int width = 128;            // model width d
  int ff = 512;               // feed-forward width
  int heads = 4;
  double dropout = 0.1;
  int frames = 160;           // S, frames of a clip at 40 fps
  int frames_per_token = 2;   // pairs of frames share a token (the network runs at 20 Hz)
  int feature_dim = 135;      // per-frame feature (dip/motion/features.h)
  int diffusion_steps = 1000; // T
  double cond_dropout = 0.1;  // probability of training with the null action

  int Tokens() const { return frames / frames_per_token; }
  // Throws std::invalid_argument naming the bad field.
  void Validate() const;
  nlohmann::json ToJson() const;
  // Missing fields keep their defaults; wrong types or values throw std::invalid_argument.
  static ModelConfig FromJson(const nlohmann::json& j);
  std::string Summary() const;  // e.g. "4 layers x 256 (ff 1024, 4 heads), 160 frames, 1 frame/token"
};

}  // namespace dip
