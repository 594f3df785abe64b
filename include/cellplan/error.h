// The one exception type of cellplan: bad input from a caller or a file.
// Ordinary outcomes (no IK solution, no feasible sequence) are results, not
// exceptions; bugs are asserts.
#pragma once

#include <stdexcept>
#include <string>

namespace cellplan {

/// Bad input. what() is one line: "FILE:LINE: FIELD: message" (parts that are
/// unknown are left out; control characters in any part are escaped). The CLI maps it to
/// exit status 2.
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

/// A token of the input as an error message may quote it: in single quotes, control
/// characters and non-ASCII bytes escaped (\n, \xHH), at most `max_length` characters of
/// it (then "..."). A message never carries more of a file than that.
std::string excerpt(const std::string& token, std::size_t max_length = 40);

}  // namespace cellplan
