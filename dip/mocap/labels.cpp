#include "dip/mocap/labels.h"

#include <array>
#include <cctype>
#include <filesystem>

#include "dip/mocap/mocap_text.h"

namespace dip {
namespace {

enum Column {
  kFile,
  kSubject,
  kTrial,
  kLabel,
  kDescription,
  kFps,
  kDataset,
  kSkeleton,
  kFrames,
  kDuration,
  kNumColumns
};
constexpr std::array<const char*, kNumColumns> kColumnNames = {
    "file", "subject", "trial",    "label",  "original_description",
    "fps",  "dataset", "skeleton", "frames", "duration_s"};
constexpr int kNumRequired = kFps + 1;

std::vector<std::string_view> SplitTabs(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  while (true) {
    const size_t tab = line.find('\t', start);
    fields.push_back(
        line.substr(start, tab == std::string_view::npos ? std::string_view::npos : tab - start));
    if (tab == std::string_view::npos) break;
    start = tab + 1;
  }
  return fields;
}

}  // namespace

bool MotionLabel::IsBvh() const {
  if (file.size() < 4) return false;
  return mocap::EqualsNoCase(std::string_view(file).substr(file.size() - 4), ".bvh");
}

std::string LabelTable::Resolve(const std::string& relative) const {
  const std::filesystem::path p(relative);
  if (p.is_absolute() || base_dir.empty()) return relative;
  return (std::filesystem::path(base_dir) / p).string();
}

LabelTable ReadLabels(const std::string& path) {
  const std::string text = mocap::ReadFileBytes(path);
  LabelTable table;
  table.source = path;
  table.base_dir = std::filesystem::path(path).parent_path().string();
  mocap::LineReader reader(text);
  std::string_view line;
  std::array<int, kNumColumns> column;
  column.fill(-1);
  size_t num_fields = 0;
  bool have_header = false;
  while (reader.Next(&line)) {
    const int number = reader.LineNumber();
    if (mocap::TrimBlanks(line).empty()) continue;
    const std::vector<std::string_view> fields = SplitTabs(line);
    if (!have_header) {
      for (size_t i = 0; i < fields.size(); ++i) {
        const std::string_view name = mocap::TrimBlanks(fields[i]);
        for (int c = 0; c < kNumColumns; ++c) {
          if (name != kColumnNames[c]) continue;
          if (column[c] >= 0)
            mocap::ThrowAt(path, number, "column '" + std::string(name) + "' appears twice");
          column[c] = static_cast<int>(i);
        }
      }
      for (int c = 0; c < kNumRequired; ++c) {
        if (column[c] < 0)
          mocap::ThrowAt(path, number, std::string("missing column '") + kColumnNames[c] + "'");
      }
      num_fields = fields.size();
      have_header = true;
      continue;
    }
    if (fields.size() != num_fields) {
      mocap::ThrowAt(path, number,
                     "expected " + std::to_string(num_fields) + " tab-separated fields, found " +
                         std::to_string(fields.size()));
    }
    const auto field = [&](int c) {
      return column[c] < 0 ? std::string_view() : mocap::TrimBlanks(fields[column[c]]);
    };
    MotionLabel row;
    row.file = std::string(field(kFile));
    row.subject = std::string(field(kSubject));
    row.trial = std::string(field(kTrial));
    row.label = std::string(field(kLabel));
    row.original_description = std::string(field(kDescription));
    row.dataset = std::string(field(kDataset));
    row.skeleton = std::string(field(kSkeleton));
    if (row.file.empty()) mocap::ThrowAt(path, number, "empty 'file'");
    if (row.label.empty()) mocap::ThrowAt(path, number, "empty 'label'");
    row.fps = mocap::ParseNumber(field(kFps), path, number);
    if (!(row.fps > 0.0)) mocap::ThrowAt(path, number, "fps must be positive");
    if (column[kFrames] >= 0) {
      const long frames = mocap::ParseInteger(field(kFrames), path, number);
      if (frames < 0 || frames > 100000000) mocap::ThrowAt(path, number, "frames out of range");
      row.frames = static_cast<int>(frames);
    }
    if (column[kDuration] >= 0) {
      row.duration_s = mocap::ParseNumber(field(kDuration), path, number);
      if (row.duration_s < 0.0) mocap::ThrowAt(path, number, "duration_s must not be negative");
    }
    table.rows.push_back(std::move(row));
  }
  if (!have_header) mocap::ThrowAt(path, reader.LineNumber(), "empty label table (no header)");
  return table;
}

}  // namespace dip
