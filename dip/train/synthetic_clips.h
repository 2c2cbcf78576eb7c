#pragma once
// Smooth random pose sequences that look roughly like a person walking, for tests,
// benchmarks and smoke runs without the prepared dataset (never for shipped weights).
#include <cstdint>

#include "dip/data/motion_dataset.h"

namespace dip {

// n canonical clips of `frames` frames at 40 fps: an upright body turning slowly and
// moving forward at 0.5-1.5 m/s, joints swinging with low-frequency sinusoids, the
// labels cycling over the actions; subjects "synthetic-<i % 4>".
ClipSet SyntheticClips(int64_t n, int frames, uint64_t seed);

}  // namespace dip
