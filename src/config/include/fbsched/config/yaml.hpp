// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one checked-YAML reader behind every configuration file: scenarios,
// deployments, QoS profiles (and the JSON run summaries, JSON being YAML).
//
// Loading rejects malformed YAML and duplicate keys anywhere in the document
// (yaml-cpp itself keeps both). Every getter knows the dotted key path of its
// node ("tasks[0].period"), so that every error is one ConfigError that reads
// "file:line:col: key: message". yaml-cpp does not appear in this header.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fbsched::config {

/// A configuration error with where it happened: "file:line:col: key: message".
/// Line and column are 1-based, 0 when unknown (then left out of what()).
/// A key path over 200 bytes or a message over 2000 is cut (values in messages
/// are quote() and far shorter).
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, int column, std::string key, std::string message);
  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  [[nodiscard]] int line() const noexcept { return line_; }
  [[nodiscard]] int column() const noexcept { return column_; }
  /// Dotted key path, e.g. "scheduler.u_ref" or "processes[1].name"; may be empty.
  [[nodiscard]] const std::string& key() const noexcept { return key_; }
  /// The message alone, without file, position and key.
  [[nodiscard]] const std::string& message() const noexcept { return message_; }

 private:
  struct Cut {};
  ConfigError(Cut, std::string file, int line, int column, std::string key, std::string message);
  std::string file_, key_, message_;
  int line_, column_;
};

/// A node of a checked document, with its file and key path. Cheap to copy.
/// A missing key is still a Node: it is not defined(), keeps the key path it
/// would have had and the position of its parent, so that fail() on it says
/// where the key is missing.
class Node {
 public:
  struct Impl;
  struct Entry;
  /// A value test and the rule it checks, for messages: "<rule>, got <value>".
  using Check = std::function<bool(double)>;

  Node();
  explicit Node(std::shared_ptr<const Impl> impl);

  /// Dotted key path; empty for the document root.
  [[nodiscard]] const std::string& key() const noexcept;
  /// File (or origin) named in messages.
  [[nodiscard]] const std::string& file() const noexcept;
  /// 1-based position; a missing key has its parent's.
  [[nodiscard]] int line() const noexcept;
  [[nodiscard]] int column() const noexcept;

  /// The key is present (its value may still be null).
  [[nodiscard]] bool defined() const noexcept;
  explicit operator bool() const noexcept { return defined(); }
  // Not noexcept: these ask yaml-cpp, whose node queries may throw (YAML::InvalidNode).
  /// Missing, or present with no value (`key:` or `~`).
  [[nodiscard]] bool is_null() const;
  [[nodiscard]] bool is_map() const;
  [[nodiscard]] bool is_sequence() const;
  [[nodiscard]] bool is_scalar() const;
  /// Number of entries of a mapping or items of a sequence; 0 otherwise.
  [[nodiscard]] std::size_t size() const;

  /// A mapping's value for `name` (not defined() if missing or if this is no mapping).
  [[nodiscard]] Node operator[](std::string_view name) const;
  /// A sequence's item `i`, key path "key[i]".
  [[nodiscard]] Node operator[](std::size_t i) const;
  /// A mapping's entries in file order; fails unless this is a mapping.
  [[nodiscard]] std::vector<Entry> entries() const;
  /// A sequence's items in order; fails unless this is a sequence.
  [[nodiscard]] std::vector<Node> items() const;

  /// Fails unless this is a mapping whose keys are all in `allowed`
  /// ("unknown key (allowed: a, b)" at the unknown key). Returns *this.
  const Node& expect_map(std::initializer_list<std::string_view> allowed) const;
  /// Fails with "<what>" ("required key is missing" by default) unless defined().
  const Node& require(std::string_view what = "required key is missing") const;

  /// Throws ConfigError at this node: file:line:col: key: message.
  [[noreturn]] void fail(std::string_view message) const;

  /// The scalar's text; fails "expected a string" otherwise.
  [[nodiscard]] std::string text() const;
  /// A finite number; fails "expected a number, got 'x'" or "must be finite, got 'x'".
  [[nodiscard]] double number() const;
  /// The same, then fails "<rule>, got <value>" unless ok(value).
  [[nodiscard]] double number(const Check& ok, std::string_view rule) const;
  /// A decimal integer; fails "expected an integer, got 'x'".
  [[nodiscard]] std::int64_t integer() const;
  /// The same, in [min, max]; fails "must be in min..max, got v" (">= min" if max is the limit).
  [[nodiscard]] std::int64_t integer(
      std::int64_t min, std::int64_t max = std::numeric_limits<std::int64_t>::max()) const;
  /// true/false (also yes/no, on/off); fails "expected true or false".
  [[nodiscard]] bool boolean() const;
  /// A list of numbers; fails "expected a list of numbers".
  [[nodiscard]] std::vector<double> numbers() const;
  /// A list of strings; fails "expected a list of strings".
  [[nodiscard]] std::vector<std::string> texts() const;
  /// A name (is_name): fails "'x' is not a valid <what> (letters, digits, '_', '-', '.';
  /// at most N bytes)".
  [[nodiscard]] std::string name(std::size_t max_bytes, std::string_view what = "name") const;
  /// A list of at most `max_items` items; fails "has N items, at most M allowed" otherwise,
  /// and "expected a list" if this is no sequence.
  const Node& expect_list(std::size_t max_items) const;
  /// One of the given words, mapped to its value. Fails "'x' is not one of: a, b",
  /// or with `prefix`: "<prefix> 'x' (expected one of: a, b)".
  template <class T>
  [[nodiscard]] T choice(std::initializer_list<std::pair<std::string_view, T>> options,
                         std::string_view prefix = {}) const;

  /// Optional forms: the fallback when the key is missing or null.
  [[nodiscard]] std::string text_or(std::string fallback) const;
  [[nodiscard]] double number_or(double fallback) const;
  [[nodiscard]] double number_or(double fallback, const Check& ok, std::string_view rule) const;

 private:
  [[noreturn]] void fail_choice(const std::string& got, const std::string& list,
                                std::string_view prefix) const;
  std::shared_ptr<const Impl> impl_;
};

/// One key-value pair of a mapping: the key's name, the key's node (for
/// messages about the key itself) and the value.
struct Node::Entry {
  std::string name;
  Node key;
  Node value;
};

template <class T>
T Node::choice(std::initializer_list<std::pair<std::string_view, T>> options,
               std::string_view prefix) const {
  const std::string got = text();
  std::string list;
  for (const auto& [word, value] : options) {
    if (got == word) return value;
    list += (list.empty() ? "" : ", ") + std::string(word);
  }
  fail_choice(got, list, prefix);
}

/// Input files (scenarios, deployments, QoS profiles, run summaries, FLL/FIS
/// designs, look-up tables) are at most this large: every one shipped is under
/// 16 KiB, and a cap keeps a mistaken path (a log, a core dump) from being read.
inline constexpr std::uintmax_t kMaxInputFileBytes = 1024 * 1024;  // 1 MiB

/// Reads a whole input file. Refuses, with ConfigError naming the file: a
/// missing or unreadable one ("cannot open <what> (no such file or
/// unreadable)"), one that is not a regular file (a device, FIFO, socket or
/// directory: "<what> is not a regular file"; `fbsched simulate /dev/zero`
/// would otherwise never return), and one over kMaxInputFileBytes. The size is
/// checked on what is read too, so a file that grows while read is refused.
[[nodiscard]] std::string read_input_file(const std::filesystem::path& file,
                                          std::string_view what = "configuration file");

/// A value quoted for a message: 'text', cut to its first 60 bytes and then
/// "...' (N bytes)" when longer, with control bytes shown as '?', so that an
/// error never repeats a megabyte of input.
[[nodiscard]] std::string quote(std::string_view value);

/// Whether `s` is a name: 1 to `max_bytes` of letters, digits, '_', '-' and
/// '.', not starting with '.' or '-' (safe in file names, CSV headers and JSON).
[[nodiscard]] bool is_name(std::string_view s, std::size_t max_bytes);

/// Parses YAML text; `file` names it in messages. Throws ConfigError for
/// malformed YAML ("malformed YAML: ...") and for a key given twice in one
/// mapping ("duplicate key (first at line N)", at the second one).
[[nodiscard]] Node parse_yaml(std::string_view text, const std::string& file);
/// Reads (read_input_file: regular files up to 1 MiB only) and parses a file;
/// `what` names it in the message if it cannot be read.
[[nodiscard]] Node load_yaml(const std::filesystem::path& file,
                             std::string_view what = "configuration file");

}  // namespace fbsched::config
