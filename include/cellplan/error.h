// The one exception type of cellplan: bad input from a caller or a file.
// Ordinary outcomes (no IK solution, no feasible sequence) are results, not
// exceptions; bugs are asserts.
#pragma once

#include <stdexcept>
#include <string>

namespace cellplan {

/// Bad input. what() is one line: "FILE:LINE: FIELD: message" (parts that are
/// unknown are left out). The CLI maps it to exit status 2.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string field, const std::string& message);
  explicit InputError(const std::string& message) : InputError("", 0, "", message) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 1-based; 0 when unknown
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string message_;
};

}  // namespace cellplan
