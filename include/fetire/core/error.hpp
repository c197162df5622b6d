#pragma once
/// \file
/// fetire's exceptions. Every error says what was wrong: the file, the key, the value and
/// what was expected, so that a user can mend the input without reading the source.

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace fetire {

/// Base of every exception thrown by fetire.
class Error : public std::runtime_error {
public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// A bad argument at the API: `what` names the argument, the value and the expectation.
class ArgumentError : public Error {
public:
  using Error::Error;
};

/// A bad input file: names the file, the key (a JSON path such as `zones.tread.layers[2]`),
/// the offending value and what was expected.
class FileError : public Error {
public:
  FileError(std::string file, std::string key, std::string value, std::string expected)
      : Error(compose(file, key, value, expected)),
        file_(std::move(file)), key_(std::move(key)), value_(std::move(value)),
        expected_(std::move(expected)) {}

  const std::string& file() const noexcept { return file_; }
  const std::string& key() const noexcept { return key_; }
  const std::string& value() const noexcept { return value_; }
  const std::string& expected() const noexcept { return expected_; }

private:
  static std::string compose(const std::string& file, const std::string& key,
                             const std::string& value, const std::string& expected) {
    std::ostringstream out;
    out << file << ": key '" << key << "': value " << value << ": expected " << expected;
    return out.str();
  }
  std::string file_, key_, value_, expected_;
};

/// A numerical failure (singular configuration, non-converged solve): says where and why.
class NumericalError : public Error {
public:
  using Error::Error;
};

namespace detail {
/// Formats `name = value (expected ...)` for ArgumentError messages.
template <typename T>
std::string argument_message(std::string_view name, const T& value, std::string_view expected) {
  std::ostringstream out;
  out << name << " = " << value << ": expected " << expected;
  return out.str();
}
} // namespace detail

/// Throws ArgumentError unless `condition` holds. The texts are views, so that a check on a
/// hot path with literal texts costs no allocation; a text built by the caller is built
/// whether the check fails or not (build it only once the condition failed, where that matters).
template <typename T>
void require_argument(bool condition, std::string_view name, const T& value, std::string_view expected) {
  if (!condition) throw ArgumentError(detail::argument_message(name, value, expected));
}

} // namespace fetire
