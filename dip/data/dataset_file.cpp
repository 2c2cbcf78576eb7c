#include "dip/data/dataset_file.h"

#include <torch/torch.h>

#include <map>
#include <stdexcept>

#include "dip/io/safetensors.h"
#include "dip/motion/pose_record.h"

namespace dip {

void WriteDatasetFile(const std::string& path, const DatasetFile& file) {
  std::map<std::string, at::Tensor> tensors;
  nlohmann::json trials = nlohmann::json::array();
  for (const auto& t : file.trials) {
    if (!t.pose.defined() || t.pose.dim() != 2 || t.pose.size(1) != kPoseDim)
      throw std::runtime_error(path + ": trial " + t.name + " has no [F, 69] pose");
    tensors["trial/" + t.name] = t.pose.to(torch::kFloat).contiguous();
    trials.push_back({{"name", t.name}, {"dataset", t.dataset}, {"subject", t.subject},
                      {"label", t.label}, {"description", t.description},
                      {"source_file", t.source_file}, {"source_fps", t.source_fps},
                      {"reverse_augment", t.reverse_augment}, {"frames", t.pose.size(0)}});
  }
  nlohmann::json meta = {{"kind", "dip-motion-dataset"}, {"version", kDatasetVersion},
                         {"fps", kMotionFps}, {"licence", file.licence}, {"trials", trials}};
  WriteSafetensors(path, tensors, meta);
}

DatasetFile ReadDatasetFile(const std::string& path) {
  TensorFile tf = ReadSafetensors(path);
  const auto& m = tf.metadata;
  if (m.value("kind", "") != "dip-motion-dataset")
    throw std::runtime_error(path + ": not a DIP motion dataset file");
  if (m.value("version", -1) != kDatasetVersion)
    throw std::runtime_error(path + ": dataset version " + std::to_string(m.value("version", -1)) +
                             ", this build reads version " + std::to_string(kDatasetVersion) +
                             " (run dip prepare-data again)");
  DatasetFile file;
  file.path = path;
  file.licence = m.value("licence", "");
  try {
    for (const auto& j : m.at("trials")) {
      Trial t;
      t.name = j.at("name");
      t.dataset = j.at("dataset");
      t.subject = j.at("subject");
      t.label = j.at("label");
      t.description = j.value("description", "");
      t.source_file = j.value("source_file", "");
      t.source_fps = j.value("source_fps", 0.0);
      t.reverse_augment = j.value("reverse_augment", false);
      auto it = tf.tensors.find("trial/" + t.name);
      if (it == tf.tensors.end()) throw std::runtime_error("trial " + t.name + " has no tensor");
      t.pose = it->second;
      if (t.pose.dim() != 2 || t.pose.size(1) != kPoseDim || t.pose.size(0) != j.at("frames").get<int64_t>())
        throw std::runtime_error("trial " + t.name + " has a tensor of the wrong shape");
      if (!torch::isfinite(t.pose).all().item<bool>())
        throw std::runtime_error("trial " + t.name + " has non-finite values");
      file.trials.push_back(std::move(t));
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": malformed trial list: " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return file;
}

}  // namespace dip
