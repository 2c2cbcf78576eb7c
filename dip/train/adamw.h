#pragma once
// AdamW (Loshchilov & Hutter: Adam with decoupled weight decay) over a named parameter
// list, with its state exposed as named tensors so a checkpoint resumes exactly.
#include <ATen/core/Tensor.h>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace dip {

struct AdamWOptions {
  double lr = 2e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
  double weight_decay = 0.01;  // applied to matrices only (not biases, norms)
};

class AdamW {
 public:
  AdamW(std::vector<std::pair<std::string, at::Tensor>> params, AdamWOptions options);

  void ZeroGrad();
  // Global gradient norm over all parameters (inf/nan if a gradient is not finite).
  double GradNorm() const;
  // Scales the gradients so their global norm is at most max_norm; returns the norm before.
  double ClipGradNorm(double max_norm);
  // One update with learning rate lr (the schedule lives with the caller).
  void Step(double lr);

  int64_t StepCount() const { return step_; }
  // State as named tensors ("m.<name>", "v.<name>") and the step count.
  std::map<std::string, at::Tensor> State() const;
  // Throws std::runtime_error if a tensor is missing or misshapen.
  void LoadState(const std::map<std::string, at::Tensor>& state, int64_t step);

 private:
  std::vector<std::pair<std::string, at::Tensor>> params_;
  std::vector<at::Tensor> m_, v_;
  AdamWOptions options_;
  int64_t step_ = 0;
};

}  // namespace dip
