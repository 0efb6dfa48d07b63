// SPDX-License-Identifier: Apache-2.0
#pragma once
// A checked output file: every write, the flush and the close are checked,
// so that a full disk (ENOSPC), a file-size limit (EFBIG) or an I/O error is
// an OutputError naming the file, never a file silently cut short.

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace fbsched::report {

/// A write that failed: "<file>: cannot write: <reason>".
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::filesystem::path& file, const std::string& what, int error_number);
  [[nodiscard]] const std::filesystem::path& file() const noexcept { return file_; }
  /// What failed ("cannot write") and the errno (0 for none).
  [[nodiscard]] const std::string& action() const noexcept { return action_; }
  [[nodiscard]] int error_number() const noexcept { return error_number_; }

 private:
  std::filesystem::path file_;
  std::string action_;
  int error_number_ = 0;
};

/// Not thread-safe. Writes are buffered; call close() to learn whether the
/// last of them reached the file (the destructor closes too, but cannot report).
class OutputFile {
 public:
  /// Creates or truncates `file`; its directory must exist. Throws OutputError.
  explicit OutputFile(std::filesystem::path file);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile();

  /// Throws OutputError on a failed write.
  void write(std::string_view bytes);
  /// Hands what is buffered to the kernel (a streamed file's block boundary).
  void flush();
  /// Flushes and closes; throws OutputError if anything was lost. Idempotent.
  void close();
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 private:
  [[noreturn]] void fail(const char* what, int error_number);
  std::filesystem::path path_;
  std::FILE* f_ = nullptr;
};

/// Writes `bytes` to `file` (created or truncated) and closes it, checked.
void write_file(const std::filesystem::path& file, std::string_view bytes);

/// Creates `dir` and its parents; throws OutputError naming it on failure.
void create_output_dir(const std::filesystem::path& dir);

}  // namespace fbsched::report
