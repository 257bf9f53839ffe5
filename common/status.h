// Status and Result<T>: errors as values at module boundaries.
//
// A Status carries one of a small closed set of codes and a human-readable
// message that names what failed and where (for file input: "path:line: ...").
// Exceptions thrown by third-party libraries (nlohmann-json, SQLite, libtorch)
// are caught in the adapter that calls them and turned into a Status.
//
// Thread-safety: values; safe to copy between threads.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace screener {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     // bad input from a user or a file (parse or validation error)
  kNotFound,            // a named thing (file, id) does not exist
  kAlreadyExists,       // a unique thing was created twice
  kFailedPrecondition,  // the system is not in a state to do this
  kCorruption,          // stored data is damaged or inconsistent
  kIOError,             // the operating system refused a read or write
  kUnavailable,         // transient: retry may succeed (disk full, busy)
  kInternal,            // a bug: an invariant did not hold
  kCancelled,           // the user stopped the operation (Ctrl-C)
  kUnauthenticated,     // the caller's credentials are missing, unknown or revoked
  kPermissionDenied,    // the caller is known but may not do this
};

// Returns a stable lower-case name for `code`, e.g. "invalid_argument".
std::string_view StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  // An OK status.
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }
  static Status InvalidArgument(std::string msg) {
    return {StatusCode::kInvalidArgument, std::move(msg)};
  }
  static Status NotFound(std::string msg) { return {StatusCode::kNotFound, std::move(msg)}; }
  static Status AlreadyExists(std::string msg) {
    return {StatusCode::kAlreadyExists, std::move(msg)};
  }
  static Status FailedPrecondition(std::string msg) {
    return {StatusCode::kFailedPrecondition, std::move(msg)};
  }
  static Status Corruption(std::string msg) { return {StatusCode::kCorruption, std::move(msg)}; }
  static Status IOError(std::string msg) { return {StatusCode::kIOError, std::move(msg)}; }
  static Status Unavailable(std::string msg) { return {StatusCode::kUnavailable, std::move(msg)}; }
  static Status Internal(std::string msg) { return {StatusCode::kInternal, std::move(msg)}; }
  static Status Cancelled(std::string msg) { return {StatusCode::kCancelled, std::move(msg)}; }
  static Status PermissionDenied(std::string msg) {
    return {StatusCode::kPermissionDenied, std::move(msg)};
  }
  static Status Unauthenticated(std::string msg) {
    return {StatusCode::kUnauthenticated, std::move(msg)};
  }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // A short, stable, machine-readable refinement of the code for callers that
  // must tell cases apart (e.g. "turn-out-of-order" among kFailedPrecondition
  // errors); "" when the code says all there is. Not shown by ToString().
  const std::string& reason() const { return reason_; }
  // A copy with reason() set to `reason`. OK statuses are returned unchanged.
  Status WithReason(std::string reason) const;

  // "invalid_argument: <message>" or "ok".
  std::string ToString() const;

  // Returns a copy whose message is "<prefix>: <message>" (for adding context
  // such as a file name). OK statuses are returned unchanged.
  Status WithContext(std::string_view prefix) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
  std::string reason_;
};

// Either a value or a non-OK Status. Construct from a T or from a Status
// (constructing from an OK Status is a bug and yields kInternal).
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(Status status)                         // NOLINT(google-explicit-constructor)
      : data_(status.ok() ? Status::Internal("Result constructed from OK status")
                          : std::move(status)) {}

  bool ok() const { return std::holds_alternative<T>(data_); }
  // The error; Status::Ok() when ok().
  Status status() const { return ok() ? Status::Ok() : std::get<Status>(data_); }

  // Precondition: ok().
  T& value() & { return std::get<T>(data_); }
  const T& value() const& { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, Status> data_;
};

}  // namespace screener

// The macros take declarations and tokens to paste, which cannot be
// parenthesised.
// NOLINTBEGIN(bugprone-macro-parentheses)

// Propagates a non-OK Status from an expression returning Status.
#define SCREENER_RETURN_IF_ERROR(expr) \
  do {                                 \
    ::screener::Status _st = (expr);   \
    if (!_st.ok()) return _st;         \
  } while (false)

#define SCREENER_CONCAT_INNER_(a, b) a##b
#define SCREENER_CONCAT_(a, b) SCREENER_CONCAT_INNER_(a, b)
// `SCREENER_ASSIGN_OR_RETURN(auto x, F());` assigns the value or returns the error.
#define SCREENER_ASSIGN_OR_RETURN(lhs, expr)                                                      \
  auto SCREENER_CONCAT_(_res_, __LINE__) = (expr);                                                \
  if (!SCREENER_CONCAT_(_res_, __LINE__).ok()) return SCREENER_CONCAT_(_res_, __LINE__).status(); \
  lhs = std::move(SCREENER_CONCAT_(_res_, __LINE__)).value()

// NOLINTEND(bugprone-macro-parentheses)
