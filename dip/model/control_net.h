#pragma once
// The ControlNet branch of eq. 4 (Fig. 3 b): keyframe joint hints J (S x 22 x 3 positions
// plus a mask) go through a 4-layer hint encoder whose last layer starts at zero, are
// added to the base token embedding on hinted frames, and run through a trainable copy
// of the base layers; after each copied layer a zero-initialised d x d link gives the
// residual that the base adds after its own matching layer.
#include <torch/nn/module.h>
#include <torch/nn/modules/container/modulelist.h>
#include <torch/nn/modules/container/sequential.h>
#include <torch/nn/pimpl.h>

#include <vector>

#include "dip/model/model_config.h"

namespace dip {

class MotionDenoiserImpl;

class ControlNetImpl : public torch::nn::Module {
 public:
  explicit ControlNetImpl(const ModelConfig& config);

  // Copies the base layers' weights into the trainable copy (ControlNet initialisation).
  void InitFromBase(MotionDenoiserImpl& base);

  // h0 [B, 1 + N, d] from MotionDenoiser::Embed; positions [B, S, 22, 3] metres in the
  // clip frame; mask [B, S, 22] (1 where hinted). Returns one residual per base layer.
  std::vector<torch::Tensor> forward(const torch::Tensor& h0, const torch::Tensor& positions,
                                     const torch::Tensor& mask);

 private:
  ModelConfig config_;
  torch::nn::Sequential hint_encoder_{nullptr};
  torch::nn::ModuleList layers_{nullptr};
  torch::nn::ModuleList links_{nullptr};
};
TORCH_MODULE(ControlNet);

}  // namespace dip
