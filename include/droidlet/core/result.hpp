#pragma once
/// @file Result<T>: a value or an expected failure (not found, ambiguous, out of reach, ...).
/// GCC 12 has no std::expected under C++20, so this is a small one of our own.

#include <string>
#include <utility>
#include <variant>

#include "droidlet/core/error.hpp"

namespace droidlet {

/// Why an expected operation did not produce a value; the dialogue layer turns these into
/// clarifications or answers.
enum class ErrorCode {
  kNotFound,         ///< nothing matched (a reference object, a node, a path)
  kAmbiguous,        ///< several things matched where one was needed
  kOutOfReach,       ///< the target exists but the body cannot get there / grasp it
  kInvalidArgument,  ///< the request itself is malformed
  kUnsupported,      ///< this agent or backend cannot do that
  kBusy,             ///< the component cannot take the request now
  kTimeout,          ///< waited too long
  kCancelled,        ///< stopped by request
  kFailed,           ///< anything else
};

/// Text name of an ErrorCode ("not_found", ...), for logs and reports.
const char* to_string(ErrorCode code) noexcept;

/// An expected failure: a code plus a human-readable message.
struct ErrorInfo {
  ErrorCode code = ErrorCode::kFailed;  ///< what kind of failure
  std::string message;                  ///< what happened, in words a user can read
};

/// Makes an ErrorInfo; `return fail(ErrorCode::kNotFound, "no chair");` converts to any Result.
inline ErrorInfo fail(ErrorCode code, std::string message) { return {code, std::move(message)}; }

/// Either a T or an ErrorInfo.
template <class T>
class [[nodiscard]] Result {
 public:
  /// A successful result.
  Result(T value) : v_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  /// A failed result.
  Result(ErrorInfo error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  /// True when a value is held.
  bool ok() const noexcept { return v_.index() == 0; }
  /// Same as ok().
  explicit operator bool() const noexcept { return ok(); }
  /// The value; throws LogicError when this is a failure (a bug in the caller).
  T& value() & { check(); return std::get<0>(v_); }
  /// The value; throws LogicError when this is a failure.
  const T& value() const& { check(); return std::get<0>(v_); }
  /// The value, moved out; throws LogicError when this is a failure.
  T&& value() && { check(); return std::get<0>(std::move(v_)); }
  /// The value or `fallback` when this is a failure.
  T value_or(T fallback) const { return ok() ? std::get<0>(v_) : std::move(fallback); }
  /// The failure; throws LogicError when this holds a value.
  const ErrorInfo& error() const {
    if (ok()) throw LogicError("Result::error() called on a successful result");
    return std::get<1>(v_);
  }
  /// Dereference the value.
  T& operator*() & { return value(); }
  /// Dereference the value.
  const T& operator*() const& { return value(); }
  /// Member access on the value.
  T* operator->() { return &value(); }
  /// Member access on the value.
  const T* operator->() const { return &value(); }

 private:
  void check() const {
    if (!ok()) throw LogicError("Result::value() on a failure: " + std::get<1>(v_).message);
  }
  std::variant<T, ErrorInfo> v_;
};

/// Success or an ErrorInfo, for operations that return nothing.
template <>
class [[nodiscard]] Result<void> {
 public:
  /// A successful result.
  Result() = default;
  /// A failed result.
  Result(ErrorInfo error) : error_(std::move(error)), ok_(false) {}  // NOLINT
  /// True on success.
  bool ok() const noexcept { return ok_; }
  /// Same as ok().
  explicit operator bool() const noexcept { return ok_; }
  /// The failure; throws LogicError on success.
  const ErrorInfo& error() const {
    if (ok_) throw LogicError("Result::error() called on a successful result");
    return error_;
  }

 private:
  ErrorInfo error_;
  bool ok_ = true;
};

/// A successful Result<void>.
inline Result<void> ok() { return {}; }

}  // namespace droidlet
