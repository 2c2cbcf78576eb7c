#pragma once
// Tensors on disk in the safetensors layout: an 8-byte little-endian header length, a
// JSON header {name: {dtype, shape, data_offsets}, "__metadata__": {...}}, then raw
// little-endian data. Independent of the LibTorch version. Our metadata is any JSON
// value stored as a string under "__metadata__"."dip" (safetensors wants string values).
#include <ATen/core/Tensor.h>

#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace dip {

struct TensorFile {
  std::map<std::string, at::Tensor> tensors;
  nlohmann::json metadata;  // what was written as metadata (object; may be empty)
};

// Writes to `path`.tmp and renames, so a crash never leaves a half-written file.
// Supported dtypes: float32, float64, float16, int64, int32, uint8, bool.
void WriteSafetensors(const std::string& path, const std::map<std::string, at::Tensor>& tensors,
                      const nlohmann::json& metadata = nlohmann::json::object());

// Throws std::runtime_error naming the file for a missing, truncated or malformed file.
TensorFile ReadSafetensors(const std::string& path);

}  // namespace dip
