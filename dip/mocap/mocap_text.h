#pragma once
// Byte-level text helpers shared by the mocap readers: whole-file reads, line iteration
// that accepts LF, CRLF and CR endings (HDM05 mixes them), blank splitting that leaves
// non-ASCII bytes alone (Latin-1 comments), locale-independent numbers, and errors of the
// form "<path>:<line>: <reason>".
#include <string>
#include <string_view>
#include <vector>

namespace dip::mocap {

// The whole file as bytes; throws std::runtime_error "<path>: cannot open file".
std::string ReadFileBytes(const std::string& path);

// Throws std::runtime_error("<path>:<line>: <reason>"); line <= 0 omits the line.
[[noreturn]] void ThrowAt(const std::string& path, int line, const std::string& reason);

class LineReader {
 public:
  // A UTF-8 byte order mark at the start is skipped.
  explicit LineReader(std::string_view text);
  // The next line without its terminator; false at the end of the text.
  bool Next(std::string_view* line);
  // 1-based number of the line last returned by Next (0 before the first).
  int LineNumber() const { return line_number_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int line_number_ = 0;
};

// Splits `line` on blanks (space, tab, CR, LF, VT, FF) into `out` (cleared first).
void SplitBlanks(std::string_view line, std::vector<std::string_view>* out);

// The line without leading and trailing blanks.
std::string_view TrimBlanks(std::string_view line);

// A finite decimal number such as "-1.5", ".0083333", "7.62852e-016" or "+2";
// anything else throws "<path>:<line>: expected a number, found '<token>'".
double ParseNumber(std::string_view token, const std::string& path, int line);
// A decimal integer; anything else throws like ParseNumber.
long ParseInteger(std::string_view token, const std::string& path, int line);
// True when `token` is a decimal integer (optional sign, digits only).
bool IsInteger(std::string_view token);

bool EqualsNoCase(std::string_view a, std::string_view b);

// Shortens a token for an error message (at most 40 bytes, printable ASCII).
std::string Quote(std::string_view token);

}  // namespace dip::mocap
