#pragma once
// Status / Result: errors cross I/O boundaries as values, never as exceptions, and the one way
// of reporting an error in this project (docs/ARCHITECTURE.md, "Errors"): a function that can
// fail returns Status (nothing else to return) or Result<T>; both are [[nodiscard]], so an error
// cannot be dropped silently. Messages name the file, line and field, or the option.
#include <string>
#include <utility>
#include <variant>

namespace jointflow {

enum class StatusCode { Ok, InvalidArgument, NotFound, IoError, ParseError, DataError, Unavailable };

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status ok() { return {}; }
  static Status invalid(std::string m) { return {StatusCode::InvalidArgument, std::move(m)}; }
  static Status io(std::string m) { return {StatusCode::IoError, std::move(m)}; }
  static Status parse(std::string m) { return {StatusCode::ParseError, std::move(m)}; }
  static Status data(std::string m) { return {StatusCode::DataError, std::move(m)}; }

  bool is_ok() const { return code_ == StatusCode::Ok; }
  explicit operator bool() const { return is_ok(); }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  StatusCode code_ = StatusCode::Ok;
  std::string message_;
};

// A value or the Status that explains why there is none.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}            // NOLINT(google-explicit-constructor)
  Result(Status status) : v_(std::move(status)) {}     // NOLINT(google-explicit-constructor)
  bool is_ok() const { return std::holds_alternative<T>(v_); }
  explicit operator bool() const { return is_ok(); }
  const T& value() const& { return std::get<T>(v_); }
  T& value() & { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  const T& operator*() const { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &std::get<T>(v_); }
  Status status() const { return is_ok() ? Status::ok() : std::get<Status>(v_); }

 private:
  std::variant<T, Status> v_;
};

}  // namespace jointflow
