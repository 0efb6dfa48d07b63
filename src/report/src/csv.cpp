// SPDX-License-Identifier: Apache-2.0
#include "fbsched/report/csv.hpp"

#include <cmath>
#include <cstdio>

namespace fbsched::report {

std::string valid_utf8(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = byte(i);
    std::size_t n = 0;              // continuation bytes
    unsigned lo = 0x80, hi = 0xBF;  // range of the first continuation byte (RFC 3629)
    if (c < 0x80) {
      o += static_cast<char>(c);
      ++i;
      continue;
    }
    if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;  // no surrogates
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    }
    std::size_t k = 0;
    while (n > 0 && k < n && i + 1 + k < s.size()) {
      const unsigned char b = byte(i + 1 + k);
      if (k == 0 ? (b < lo || b > hi) : (b < 0x80 || b > 0xBF)) break;
      ++k;
    }
    if (n > 0 && k == n) {
      o.append(s.substr(i, n + 1));
      i += n + 1;
    } else {
      o += "\xEF\xBF\xBD";  // one U+FFFD per maximal invalid prefix (Unicode §3.9)
      i += n > 0 ? k + 1 : 1;
    }
  }
  return o;
}

std::string csv_field(std::string_view text) {
  std::string s = valid_utf8(text);
  bool quote = false;
  for (const char c : s)
    if (c == ',' || c == '"' || static_cast<unsigned char>(c) < 0x20 || c == 0x7F) quote = true;
  if (!quote) return s;
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"') o += '"';
    o += c;
  }
  return o + "\"";
}

std::string csv_number(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

CsvWriter::CsvWriter(const std::filesystem::path& file) : out_(file) {}

void CsvWriter::field(std::string_view f) {
  if (!first_) record_ += ',';
  record_ += f;
  first_ = false;
}

CsvWriter& CsvWriter::text(std::string_view s) {
  field(csv_field(s));
  return *this;
}
CsvWriter& CsvWriter::number(double v) {
  field(csv_number(v));
  return *this;
}
CsvWriter& CsvWriter::integer(std::uint64_t v) {
  field(std::to_string(v));
  return *this;
}
CsvWriter& CsvWriter::integer(std::int64_t v) {
  field(std::to_string(v));
  return *this;
}
CsvWriter& CsvWriter::missing() {
  field("");
  return *this;
}

void CsvWriter::end() {
  pending_ += record_;
  pending_ += '\n';
  record_.clear();
  first_ = true;
  // Whole records go to the file in blocks of about 64 KiB.
  if (pending_.size() >= 65536) {
    out_.write(pending_);
    pending_.clear();
  }
}

void CsvWriter::flush() {
  out_.write(pending_);
  pending_.clear();
  out_.flush();
}

void CsvWriter::close() {
  if (!first_) end();  // a record left open is still a whole line
  out_.write(pending_);
  pending_.clear();
  out_.close();
}

}  // namespace fbsched::report
