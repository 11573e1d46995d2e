// Exceptions thrown by the bfar library.
//
// Library code never prints, exits or aborts: every failure is one of these
// exceptions, and its what() names what was wrong (a field and its value, a
// file and the problem) so a caller can show it to a user unchanged.
#pragma once

#include <charconv>
#include <stdexcept>
#include <string>
#include <utility>

namespace bfar {

/// The shortest text that reads back as `value` ("0.5", "1e-07", "nan"):
/// how error messages show a number.
inline std::string number_text(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

/// Base of every exception the library throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An invalid parameter: names the field, the value and the reason.
/// what() reads "<field> = <value>: <reason>".
class ConfigError : public Error {
 public:
  ConfigError(std::string field, std::string value, std::string reason)
      : Error(field + " = " + value + ": " + reason),
        field_(std::move(field)),
        value_(std::move(value)),
        reason_(std::move(reason)) {}
  const std::string& field() const noexcept { return field_; }
  const std::string& value() const noexcept { return value_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string field_, value_, reason_;
};

/// Input data that cannot be processed (mismatched sizes, NaN in a float
/// scan, ...). what() says which element was wrong.
class InputError : public Error {
 public:
  using Error::Error;
};

/// A file that cannot be read or written, or whose content is malformed.
/// what() reads "<path>: <problem>".
class IoError : public Error {
 public:
  IoError(std::string path, std::string problem)
      : Error(path + ": " + problem), path_(std::move(path)), problem_(std::move(problem)) {}
  const std::string& path() const noexcept { return path_; }
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string path_, problem_;
};

/// A backend that is unknown, not compiled in, or not supported here.
class BackendError : public Error {
 public:
  using Error::Error;
};

}  // namespace bfar
