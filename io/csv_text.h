// Scanning and formatting helpers for the plain comma-separated text formats
// of io/ (the Argoverse forecasting CSV and its "<stem>.classes" side file).
//
// No quoting: Argoverse never quotes a field, so a field is exactly the bytes
// between two commas. Lines end with "\n" or "\r\n"; the last line may lack
// its newline; blank lines are skipped (as pandas, which argoverse-api uses,
// does); a UTF-8 byte order mark at the start is ignored.
//
//   ssli::io::CsvLineScanner lines(text);
//   std::string_view line, fields[6];
//   while (lines.Next(&line)) {
//     int n = ssli::io::SplitCsvFields(line, fields, 6);  // n may exceed 6
//     ... lines.line_number() is the 1-based file line of `line` ...
//   }
#pragma once

#include <string>
#include <string_view>

namespace ssli::io {

// Iterates over the non-blank lines of a text buffer it does not own (the
// buffer must outlive the scanner and every view it returns).
class CsvLineScanner {
 public:
  explicit CsvLineScanner(std::string_view text);

  // Sets *line to the next non-blank line without its line ending; false at
  // the end of the text.
  bool Next(std::string_view* line);

  // 1-based file line number of the line last returned by Next (0 before).
  int line_number() const { return line_number_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int line_number_ = 0;
};

// Splits `line` at commas. Stores the first min(count, max_fields) fields in
// fields[0..] and returns the total field count (>= 1; may exceed
// max_fields, which callers report as "too many fields").
int SplitCsvFields(std::string_view line, std::string_view* fields, int max_fields);

enum class NumberStatus { kOk, kNotANumber, kNotFinite, kOutOfRange };

// Parses all of `text` as a decimal double (std::from_chars, general format:
// no leading '+' or whitespace, no hex). "nan", "inf" and "infinity" parse
// but give kNotFinite; a magnitude beyond double range gives kOutOfRange.
// *value is set only on kOk.
NumberStatus ParseFiniteDouble(std::string_view text, double* value);

// Words for a failed NumberStatus, e.g. "is not a number".
const char* NumberStatusProblem(NumberStatus status);

// Appends the shortest decimal text that parses back to exactly `value`
// (std::to_chars round-trip guarantee).
void AppendShortestDouble(double value, std::string* out);

// Reads a whole regular file (at most kMaxInputFileBytes, io/regular_file.h)
// into *contents. False with "<path>: <reason>" for a missing or unreadable
// file, a directory, FIFO or device, or a file over the limit.
bool ReadTextFile(const std::string& path, std::string* contents, std::string* error);

}  // namespace ssli::io
