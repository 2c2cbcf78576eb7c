#include "dip/mocap/mocap_text.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace dip::mocap {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

}  // namespace

std::string ReadFileBytes(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw std::runtime_error(path + ": is a directory");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  const std::streamoff size = in.tellg();
  if (size < 0) throw std::runtime_error(path + ": cannot read file");
  std::string bytes(static_cast<size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), size)) throw std::runtime_error(path + ": read error");
  return bytes;
}

void ThrowAt(const std::string& path, int line, const std::string& reason) {
  if (line > 0) throw std::runtime_error(path + ":" + std::to_string(line) + ": " + reason);
  throw std::runtime_error(path + ": " + reason);
}

LineReader::LineReader(std::string_view text) : text_(text) {
  if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
}

bool LineReader::Next(std::string_view* line) {
  if (pos_ >= text_.size()) return false;
  size_t end = pos_;
  while (end < text_.size() && text_[end] != '\n' && text_[end] != '\r') ++end;
  *line = text_.substr(pos_, end - pos_);
  if (end < text_.size()) {
    // "\r\n" is one terminator; a lone '\r' or '\n' is one too.
    if (text_[end] == '\r' && end + 1 < text_.size() && text_[end + 1] == '\n') ++end;
    ++end;
  }
  pos_ = end;
  ++line_number_;
  return true;
}

void SplitBlanks(std::string_view line, std::vector<std::string_view>* out) {
  out->clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsBlank(line[i])) ++i;
    const size_t start = i;
    while (i < line.size() && !IsBlank(line[i])) ++i;
    if (i > start) out->push_back(line.substr(start, i - start));
  }
}

std::string_view TrimBlanks(std::string_view line) {
  size_t begin = 0;
  size_t end = line.size();
  while (begin < end && IsBlank(line[begin])) ++begin;
  while (end > begin && IsBlank(line[end - 1])) --end;
  return line.substr(begin, end - begin);
}

double ParseNumber(std::string_view token, const std::string& path, int line) {
  std::string_view digits = token;
  const bool plus = !digits.empty() && digits.front() == '+';
  if (plus) digits.remove_prefix(1);
  // from_chars is locale-independent and takes no '+' and no hex prefix.
  bool ok = !digits.empty() && digits.front() != '+' && !(plus && digits.front() == '-');
  double value = 0.0;
  if (ok) {
    const char* first = digits.data();
    const char* last = first + digits.size();
    const auto [ptr, ec] = std::from_chars(first, last, value, std::chars_format::general);
    ok = ec == std::errc() && ptr == last && std::isfinite(value);
  }
  if (!ok) ThrowAt(path, line, "expected a number, found '" + Quote(token) + "'");
  return value;
}

bool IsInteger(std::string_view token) {
  size_t i = (!token.empty() && (token[0] == '-' || token[0] == '+')) ? 1 : 0;
  if (i == token.size()) return false;
  for (; i < token.size(); ++i) {
    if (token[i] < '0' || token[i] > '9') return false;
  }
  return true;
}

long ParseInteger(std::string_view token, const std::string& path, int line) {
  std::string_view digits = token;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  long value = 0;
  bool ok = IsInteger(token);
  if (ok) {
    const char* last = digits.data() + digits.size();
    const auto [ptr, ec] = std::from_chars(digits.data(), last, value);
    ok = ec == std::errc() && ptr == last;
  }
  if (!ok) ThrowAt(path, line, "expected an integer, found '" + Quote(token) + "'");
  return value;
}

bool EqualsNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

std::string Quote(std::string_view token) {
  std::string out;
  for (char c : token.substr(0, 40)) {
    const auto u = static_cast<unsigned char>(c);
    out += (u >= 0x20 && u < 0x7f) ? c : '?';
  }
  if (token.size() > 40) out += "...";
  return out;
}

}  // namespace dip::mocap
