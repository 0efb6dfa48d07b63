// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one CSV writer behind every CSV file fbsched writes (docs/outputs.md):
//   - RFC 4180 quoting: a field holding a comma, a double quote, CR, LF or any
//     other control character is written in double quotes, quotes doubled;
//   - records end in LF (not RFC 4180's CRLF; every CSV reader takes both);
//   - numbers are %.10g, so identical runs give identical bytes;
//   - a missing value, and every non-finite number (NaN, ±inf), is an empty
//     field: no file holds "nan", "inf" or a -1 that means "none";
//   - text is valid UTF-8: invalid bytes become U+FFFD.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "fbsched/report/file.hpp"

namespace fbsched::report {

/// `s` with every invalid UTF-8 sequence replaced by U+FFFD.
[[nodiscard]] std::string valid_utf8(std::string_view s);
/// One CSV field for `text`, quoted if it needs it.
[[nodiscard]] std::string csv_field(std::string_view text);
/// %.10g, or "" (the missing value) for NaN and ±inf.
[[nodiscard]] std::string csv_number(double v);

/// Writes one CSV file record by record, through a checked OutputFile.
/// Usage: `CsvWriter c(path); c.text("t").text("err").end(); ... c.close();`
class CsvWriter {
 public:
  /// Creates or truncates `file`; throws OutputError.
  explicit CsvWriter(const std::filesystem::path& file);

  CsvWriter& text(std::string_view s);
  CsvWriter& number(double v);
  CsvWriter& number(std::optional<double> v) { return v ? number(*v) : missing(); }
  CsvWriter& integer(std::uint64_t v);
  CsvWriter& integer(std::int64_t v);
  CsvWriter& missing();
  /// Ends the record.
  void end();
  /// Hands the ended records to the kernel (not the one being built): a reader,
  /// or what is left after a crash, sees whole records only.
  void flush();
  /// Throws OutputError if any record was not written.
  void close();
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return out_.path(); }

 private:
  void field(std::string_view f);
  OutputFile out_;
  std::string record_;   // the record being built
  std::string pending_;  // whole records not yet written
  bool first_ = true;
};

}  // namespace fbsched::report
