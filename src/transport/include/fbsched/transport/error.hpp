// SPDX-License-Identifier: Apache-2.0
#pragma once
// Errors. Setting up (participants, endpoints, configuration) throws
// TransportError; the hot path (write, take) returns a Status instead.

#include <stdexcept>
#include <string>
#include <utility>

namespace fbsched::transport {

enum class Errc {
  ok,
  bound_exceeded,    ///< a sequence or string is longer than its IDL bound
  timeout,           ///< a reliable write blocked longer than max_blocking
  out_of_resources,  ///< the middleware refused for lack of resources
  bad_parameter,     ///< e.g. an embedded NUL in a string
  middleware         ///< any other vendor error; the message has its code
};

/// Result of a hot-path operation. Cheap when ok (no allocation).
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Errc code, std::string message) : code_(code), message_(std::move(message)) {}
  [[nodiscard]] bool ok() const noexcept { return code_ == Errc::ok; }
  explicit operator bool() const noexcept { return ok(); }
  [[nodiscard]] Errc code() const noexcept { return code_; }
  [[nodiscard]] const std::string& message() const noexcept { return message_; }

 private:
  Errc code_ = Errc::ok;
  std::string message_;
};

/// Thrown by every set-up operation; what() is meant for the user.
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace fbsched::transport
