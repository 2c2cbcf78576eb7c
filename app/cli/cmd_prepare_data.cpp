// `dip prepare-data`: retargets the raw mocap listed in labels.tsv into assets/data/.
#include <CLI/CLI.hpp>

#include <iostream>
#include <sstream>

#include "app/cli/command_registry.h"
#include "dip/data/motion_dataset.h"
#include "dip/data/prepare_dataset.h"

namespace dipcli {
namespace {

std::set<std::string> SplitList(const std::string& s) {
  std::set<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.insert(item);
  return out;
}

const CommandRegistrar kPrepare(
    "prepare-data", "Retarget the mocap in labels.tsv to our skeleton and write the dataset",
    [](CLI::App& sub) -> std::function<int()> {
      auto opts = std::make_shared<dip::PrepareOptions>();
      auto val = std::make_shared<std::string>("09,10,113,tr");
      auto rev = std::make_shared<std::string>("cmu/111_09,cmu/114_04,cmu/77_18");
      opts->mocap_dir = "../shared/data/mocap";
      opts->out_dir = dip::DefaultDatasetDir();
      sub.add_option("--mocap", opts->mocap_dir, "Folder holding labels.tsv and the mocap files")
          ->capture_default_str();
      sub.add_option("--out", opts->out_dir, "Output folder")->capture_default_str();
      sub.add_option("--validation-subjects", *val, "Comma-separated held-out subjects")->capture_default_str();
      sub.add_option("--reverse", *rev, "Trials also used played backwards")->capture_default_str();
      return [opts, val, rev]() {
        opts->validation_subjects = SplitList(*val);
        opts->reverse_trials = SplitList(*rev);
        const auto summary = dip::PrepareDataset(*opts, [](const std::string& l) { std::cout << l << "\n"; });
        std::cout << "\nwrote " << opts->out_dir << "\n" << summary;
        return 0;
      };
    });

}  // namespace
}  // namespace dipcli
