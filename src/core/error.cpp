#include "cellplan/error.h"

namespace cellplan {
namespace {

/// Control characters as escapes, so that a message stays one line whatever it quotes.
std::string one_line(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (u < 0x20 || u == 0x7f) {
      static const char* kHex = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    } else {
      out += c;
    }
  }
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
    if (shown == max_length) {
      out += "...";
      break;
    }
    const auto u = static_cast<unsigned char>(c);
    static const char* kHex = "0123456789abcdef";
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (u < 0x20 || u >= 0x7f) {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    } else {
      out += c;
    }
    ++shown;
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
