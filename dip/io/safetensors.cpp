#include "dip/io/safetensors.h"

#include <torch/torch.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace dip {
namespace {

struct DtypeInfo {
  const char* name;
  at::ScalarType type;
};
constexpr DtypeInfo kDtypes[] = {{"F32", at::kFloat}, {"F64", at::kDouble}, {"F16", at::kHalf},
                                 {"I64", at::kLong},  {"I32", at::kInt},    {"U8", at::kByte},
                                 {"BOOL", at::kBool}};

const char* DtypeName(at::ScalarType t) {
  for (const auto& d : kDtypes)
    if (d.type == t) return d.name;
  throw std::runtime_error(std::string("safetensors: unsupported dtype ") + c10::toString(t));
}

at::ScalarType DtypeFromName(const std::string& path, const std::string& name) {
  for (const auto& d : kDtypes)
    if (name == d.name) return d.type;
  throw std::runtime_error(path + ": unsupported tensor dtype '" + name + "'");
}

[[noreturn]] void Fail(const std::string& path, const std::string& why) {
  throw std::runtime_error(path + ": " + why);
}

}  // namespace

void WriteSafetensors(const std::string& path, const std::map<std::string, at::Tensor>& tensors,
                      const nlohmann::json& metadata) {
  nlohmann::json header = nlohmann::json::object();
  std::vector<at::Tensor> blobs;
  size_t offset = 0;
  for (const auto& [name, tensor] : tensors) {
    if (name == "__metadata__") throw std::runtime_error("safetensors: reserved tensor name");
    auto t = tensor.detach().to(at::kCPU).contiguous();
    const size_t bytes = static_cast<size_t>(t.numel()) * t.element_size();
    header[name] = {{"dtype", DtypeName(t.scalar_type())},
                    {"shape", t.sizes().vec()},
                    {"data_offsets", {offset, offset + bytes}}};
    offset += bytes;
    blobs.push_back(t);
  }
  header["__metadata__"] = {{"dip", metadata.dump()}};
  std::string text = header.dump();
  while ((text.size() + 8) % 8 != 0) text.push_back(' ');  // align the data to 8 bytes

  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) Fail(tmp, "cannot open for writing");
    uint64_t n = text.size();
    unsigned char len[8];
    for (int i = 0; i < 8; ++i) len[i] = static_cast<unsigned char>((n >> (8 * i)) & 0xff);
    out.write(reinterpret_cast<const char*>(len), 8);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    for (const auto& t : blobs)
      out.write(static_cast<const char*>(t.data_ptr()),
                static_cast<std::streamsize>(t.numel() * t.element_size()));
    if (!out) Fail(tmp, "write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) Fail(path, "cannot rename " + tmp + ": " + ec.message());
}

TensorFile ReadSafetensors(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open (missing file or no permission)");
  in.seekg(0, std::ios::end);
  const auto file_size = static_cast<uint64_t>(in.tellg());
  in.seekg(0);
  if (file_size < 8) Fail(path, "truncated: shorter than the 8-byte header length");
  unsigned char len[8];
  in.read(reinterpret_cast<char*>(len), 8);
  uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= static_cast<uint64_t>(len[i]) << (8 * i);
  if (n > file_size - 8) Fail(path, "truncated or not a safetensors file (header length " +
                                        std::to_string(n) + " exceeds the file)");
  std::string text(n, '\0');
  in.read(text.data(), static_cast<std::streamsize>(n));
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    Fail(path, std::string("malformed header JSON: ") + e.what());
  }
  if (!header.is_object()) Fail(path, "header is not a JSON object");
  const uint64_t data_start = 8 + n;
  const uint64_t data_size = file_size - data_start;

  TensorFile result;
  result.metadata = nlohmann::json::object();
  for (auto it = header.begin(); it != header.end(); ++it) {
    if (it.key() == "__metadata__") {
      if (it->contains("dip")) {
        try {
          result.metadata = nlohmann::json::parse(it->at("dip").get<std::string>());
        } catch (const std::exception& e) {
          Fail(path, std::string("malformed metadata: ") + e.what());
        }
      }
      continue;
    }
    try {
      const auto type = DtypeFromName(path, it->at("dtype").get<std::string>());
      const auto shape = it->at("shape").get<std::vector<int64_t>>();
      const auto offsets = it->at("data_offsets").get<std::vector<uint64_t>>();
      if (offsets.size() != 2 || offsets[1] < offsets[0] || offsets[1] > data_size)
        Fail(path, "tensor '" + it.key() + "' lies outside the file (truncated?)");
      auto t = torch::empty(shape, torch::TensorOptions().dtype(type));
      const uint64_t bytes = static_cast<uint64_t>(t.numel()) * t.element_size();
      if (bytes != offsets[1] - offsets[0])
        Fail(path, "tensor '" + it.key() + "' has " + std::to_string(offsets[1] - offsets[0]) +
                       " bytes but its shape needs " + std::to_string(bytes));
      in.seekg(static_cast<std::streamoff>(data_start + offsets[0]));
      in.read(static_cast<char*>(t.data_ptr()), static_cast<std::streamsize>(bytes));
      if (!in) Fail(path, "truncated while reading tensor '" + it.key() + "'");
      result.tensors.emplace(it.key(), t);
    } catch (const nlohmann::json::exception& e) {
      Fail(path, "malformed entry '" + it.key() + "': " + e.what());
    }
  }
  return result;
}

}  // namespace dip
