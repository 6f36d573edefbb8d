#pragma once
// voxbench::core errors and results.
//
// Index:
//   Error      - a recoverable failure: a message that names the file, key or line.
//   Result<T>  - an expected-style value-or-Error (C++20 has no std::expected).
//   Status     - Result<void>.
#include <cassert>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace voxbench::core {

/// A recoverable failure (bad config, missing file, GL context...). `message` is complete and
/// user-facing; `details` holds further lines (e.g. every error of a config file).
struct Error {
  std::string message;
  std::vector<std::string> details{};

  /// The message and every detail, one per line.
  [[nodiscard]] std::string describe() const {
    std::string out = message;
    for (const auto& d : details) {
      out += "\n  ";
      out += d;
    }
    return out;
  }
};

/// Either a T or an Error. Accessing the wrong alternative is a programmer bug (assert).
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT: implicit by design
  Result(Error error) : v_(std::move(error)) {}  // NOLINT: implicit by design

  [[nodiscard]] bool ok() const noexcept { return v_.index() == 0; }
  explicit operator bool() const noexcept { return ok(); }

  [[nodiscard]] T& value() & {
    assert(ok());
    return std::get<0>(v_);
  }
  [[nodiscard]] const T& value() const& {
    assert(ok());
    return std::get<0>(v_);
  }
  [[nodiscard]] T&& value() && {
    assert(ok());
    return std::get<0>(std::move(v_));
  }
  [[nodiscard]] const Error& error() const {
    assert(!ok());
    return std::get<1>(v_);
  }

  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, Error> v_;
};

/// Success or an Error.
template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : error_(std::move(error)), failed_(true) {}  // NOLINT: implicit by design

  [[nodiscard]] bool ok() const noexcept { return !failed_; }
  explicit operator bool() const noexcept { return ok(); }
  [[nodiscard]] const Error& error() const {
    assert(failed_);
    return error_;
  }

 private:
  Error error_{};
  bool failed_ = false;
};

using Status = Result<void>;

}  // namespace voxbench::core
