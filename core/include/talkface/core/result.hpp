#pragma once
/// \file result.hpp
/// Result<T>: a value or an error message, for loading and start-up paths. The core builds with
/// -fno-exceptions, so failures are returned, never thrown; only firmware_app turns an error
/// into an exit code. Messages name the thing (file, key, field) and the reason.

#include <string>
#include <utility>
#include <variant>

namespace talkface::core {

/// An error message that names what failed and why, e.g. "lexicon.bin: bad magic".
struct Error {
  std::string message;
};

/// A value of type T, or an Error. Cheap to move; check ok() before value().
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT: implicit by design
  Result(Error error) : v_(std::move(error)) {}  // NOLINT: implicit by design
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { return *std::get_if<0>(&v_); }
  const T& value() const& { return *std::get_if<0>(&v_); }
  T&& value() && { return std::move(*std::get_if<0>(&v_)); }
  const Error& error() const { return *std::get_if<1>(&v_); }

 private:
  std::variant<T, Error> v_;
};

/// Result of an operation with no value: ok, or an Error.
struct Status {
  Status() = default;
  Status(Error e) : failed(true), error(std::move(e)) {}  // NOLINT: implicit by design
  bool ok() const { return !failed; }
  explicit operator bool() const { return ok(); }
  bool failed = false;
  Error error;
};

}  // namespace talkface::core
