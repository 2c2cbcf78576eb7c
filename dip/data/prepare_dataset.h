#pragma once
// Building the prepared dataset from the raw mocap (dip prepare-data): read every trial
// listed in labels.tsv, retarget it to our skeleton, resample it to 40 fps, and write one
// dataset file per source dataset plus summary.json (clips and minutes per label).
#include <functional>
#include <set>
#include <string>

namespace dip {

struct PrepareOptions {
  std::string mocap_dir;   // the folder with labels.tsv
  std::string out_dir;     // e.g. assets/data
  std::set<std::string> validation_subjects = {"09", "10", "113", "tr"};
  // Trials also used played backwards: getting up from a chair -> sitting down, getting
  // up from lying -> lying down (CMU's 111_09, 114_04 start seated; 77_18 starts lying).
  std::set<std::string> reverse_trials = {"cmu/111_09", "cmu/114_04", "cmu/77_18"};
};

// Returns the summary JSON text that was written; `log` receives one line per trial.
std::string PrepareDataset(const PrepareOptions& options, const std::function<void(const std::string&)>& log);

}  // namespace dip
