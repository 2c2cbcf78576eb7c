#pragma once
// Unguided sampling from the motion prior: respaced ancestral sampling (eq. 3) in the
// normalised feature space, decoded to pose records. The implicit policy builds its own
// guided loop from the same pieces.
#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include "dip/model/motion_prior.h"

namespace dip {

struct SampleRequest {
  at::Tensor action;                 // int64 [B] (-1: unconditioned)
  const JointHints* hints = nullptr; // ControlNet hints [B, ...] (needs a ControlNet)
  int steps = 100;                   // respaced steps (50, 100, ..., T)
  at::Generator generator;           // undefined: torch's default generator
};

// Returns canonical pose records [B, S, 69].
at::Tensor SampleMotion(const MotionPrior& prior, const SampleRequest& request);

}  // namespace dip
