#include "cellplan/error.h"

namespace cellplan {
namespace {

/// c as the messages write it: \n, \r and \t, other control bytes (and, with
/// `non_ascii`, every byte of 0x7f and above) as \xHH, the rest as it is.
void append_escaped(std::string& out, char c, bool non_ascii) {
  static const char* kHex = "0123456789abcdef";
  const auto u = static_cast<unsigned char>(c);
  if (c == '\n') out += "\\n";
  else if (c == '\r') out += "\\r";
  else if (c == '\t') out += "\\t";
  else if (u < 0x20 || u == 0x7f || (non_ascii && u > 0x7f)) {
    out += "\\x";
    out += kHex[u >> 4];
    out += kHex[u & 15];
  } else {
    out += c;
  }
}

/// Control characters as escapes, so that a message stays one line whatever it quotes
/// (its own UTF-8, "N·m", stays).
std::string one_line(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) append_escaped(out, c, false);
  return out;
}

std::string compose(const std::string& file, int line, const std::string& field,
                    const std::string& message) {
  std::string out;
  if (!file.empty()) {
    out += file;
    if (line > 0) out += ":" + std::to_string(line);
    out += ": ";
  }
  if (!field.empty()) out += field + ": ";
  return one_line(out + message);
}
}  // namespace

std::string excerpt(const std::string& token, std::size_t max_length) {
  std::string out = "'";
  std::size_t shown = 0;
  for (char c : token) {
    if (shown++ == max_length) {
      out += "...";
      break;
    }
    append_escaped(out, c, true);  // the input's bytes, whatever they are, as ASCII
  }
  return out + "'";
}

InputError::InputError(std::string file, int line, std::string field, const std::string& message)
    : std::runtime_error(compose(file, line, field, message)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      message_(message) {}

}  // namespace cellplan
