#pragma once
/// \file result.hpp
/// Result<T>: a value or an error message, for loading and start-up paths. The core builds with
/// -fno-exceptions, so failures are returned, never thrown; only firmware_app turns an error
/// into an exit code. Messages name the thing (file, key, field) and the reason.

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace talkface::core {

/// An error message that names what failed and why, e.g. "lexicon.bin: bad magic".
struct Error {
  std::string message;
};

/// A value of type T, or an Error. Cheap to move; check ok() before value(). value() on an
/// error, and error() on a value, are bugs: they assert in debug builds (release builds do not
/// check, as std::optional's operator* does not).
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT: implicit by design
  Result(Error error) : v_(std::move(error)) {}  // NOLINT: implicit by design
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & {
    assert(ok() && "Result::value() on an error");
    return *std::get_if<0>(&v_);
  }
  const T& value() const& {
    assert(ok() && "Result::value() on an error");
    return *std::get_if<0>(&v_);
  }
  T&& value() && {
    assert(ok() && "Result::value() on an error");
    return std::move(*std::get_if<0>(&v_));
  }
  const Error& error() const {
    assert(!ok() && "Result::error() on a value");
    return *std::get_if<1>(&v_);
  }

 private:
  std::variant<T, Error> v_;
};

/// Result of an operation with no value: ok, or an Error. The same accessors as Result, and
/// [[nodiscard]] like it, so an ignored failure is a compiler warning (cast to void to mean it).
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error e) : failed_(true), error_(std::move(e)) {}  // NOLINT: implicit by design
  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  const Error& error() const {
    assert(!ok() && "Status::error() on success");
    return error_;
  }

 private:
  bool failed_ = false;
  Error error_;
};

}  // namespace talkface::core
