#include "dip/model/model_config.h"

#include <stdexcept>

namespace dip {
namespace {

template <typename T>
void Read(const nlohmann::json& j, const char* key, T* value) {
  if (!j.contains(key)) return;
  try {
    *value = j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw std::invalid_argument(std::string("model config: field '") + key + "' has the wrong type");
  }
}

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("model config: " + what);
}

}  // namespace

void ModelConfig::Validate() const {
  Require(layers >= 1 && layers <= 64, "layers must be in [1, 64]");
  Require(width >= 8 && width <= 4096, "width must be in [8, 4096]");
  Require(heads >= 1 && width % heads == 0, "width must be a multiple of heads");
  Require(ff >= 1, "ff must be positive");
  Require(dropout >= 0.0 && dropout < 1.0, "dropout must be in [0, 1)");
  Require(frames >= 1, "frames must be positive");
  Require(frames_per_token >= 1 && frames % frames_per_token == 0,
          "frames must be a multiple of frames_per_token");
  Require(feature_dim >= 1, "feature_dim must be positive");
  Require(diffusion_steps >= 1, "diffusion_steps must be positive");
  Require(cond_dropout >= 0.0 && cond_dropout <= 1.0, "cond_dropout must be in [0, 1]");
}

nlohmann::json ModelConfig::ToJson() const {
  return {{"layers", layers},           {"width", width},
          {"ff", ff},                   {"heads", heads},
          {"dropout", dropout},         {"frames", frames},
          {"frames_per_token", frames_per_token}, {"feature_dim", feature_dim},
          {"diffusion_steps", diffusion_steps},   {"cond_dropout", cond_dropout}};
}

ModelConfig ModelConfig::FromJson(const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("model config: not a JSON object");
  ModelConfig c;
  Read(j, "layers", &c.layers);
  Read(j, "width", &c.width);
  Read(j, "ff", &c.ff);
  Read(j, "heads", &c.heads);
  Read(j, "dropout", &c.dropout);
  Read(j, "frames", &c.frames);
  Read(j, "frames_per_token", &c.frames_per_token);
  Read(j, "feature_dim", &c.feature_dim);
  Read(j, "diffusion_steps", &c.diffusion_steps);
  Read(j, "cond_dropout", &c.cond_dropout);
  c.Validate();
  return c;
}

std::string ModelConfig::Summary() const {
  return std::to_string(layers) + " layers x " + std::to_string(width) + " (ff " +
         std::to_string(ff) + ", " + std::to_string(heads) + " heads), " + std::to_string(frames) +
         " frames, " + std::to_string(frames_per_token) + " frame(s)/token";
}

}  // namespace dip
