// SPDX-License-Identifier: Apache-2.0
#include "fbsched/report/file.hpp"

#include <cerrno>
#include <system_error>

namespace fbsched::report {

OutputError::OutputError(const std::filesystem::path& file, const std::string& what,
                         int error_number)
    : std::runtime_error(
          file.string() + ": " + what +
          (error_number != 0
               ? ": " + std::error_code(error_number, std::generic_category()).message()
               : "")),
      file_(file),
      action_(what),
      error_number_(error_number) {}

OutputFile::OutputFile(std::filesystem::path file)
    : path_(std::move(file)), f_(std::fopen(path_.c_str(), "wb")) {
  if (f_ == nullptr) throw OutputError(path_, "cannot create", errno);
  // Unbuffered: the callers write whole records in blocks, and each block is
  // then one write(2), so a process killed between two leaves no torn record.
  (void)std::setvbuf(f_, nullptr, _IONBF, 0);
}

OutputFile::~OutputFile() {
  if (f_ != nullptr) (void)std::fclose(f_);
}

void OutputFile::fail(const char* what, int error_number) {
  // The file is given up: a later close() must not report success.
  if (f_ != nullptr) (void)std::fclose(f_);
  f_ = nullptr;
  throw OutputError(path_, what, error_number);
}

void OutputFile::write(std::string_view bytes) {
  if (f_ == nullptr) throw OutputError(path_, "cannot write: the file is closed", 0);
  if (bytes.empty()) return;
  errno = 0;
  if (std::fwrite(bytes.data(), 1, bytes.size(), f_) != bytes.size())
    fail("cannot write", errno != 0 ? errno : EIO);
}

void OutputFile::flush() {
  if (f_ == nullptr) return;
  errno = 0;
  if (std::fflush(f_) != 0) fail("cannot write", errno != 0 ? errno : EIO);
}

void OutputFile::close() {
  if (f_ == nullptr) return;
  flush();
  std::FILE* f = f_;
  f_ = nullptr;
  errno = 0;
  if (std::fclose(f) != 0) throw OutputError(path_, "cannot write", errno != 0 ? errno : EIO);
}

void write_file(const std::filesystem::path& file, std::string_view bytes) {
  OutputFile out(file);
  out.write(bytes);
  out.close();
}

void create_output_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(dir, "cannot create the output directory", ec.value());
}

}  // namespace fbsched::report
