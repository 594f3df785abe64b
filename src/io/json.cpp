#include "cellplan/json.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace cellplan {

std::string format_number(double x) {
  if (!std::isfinite(x)) return "null";
  if (x == 0.0) return "0";  // also folds -0
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

namespace {

// Bytes above 0x7f pass through: the strings come from UTF-8 files (labels, names).
void escape(std::string& out, const std::string& s) {
  out += '"';
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

bool is_flat(const Json& array) {
  for (const Json& item : array) {
    if (item.is_structured()) return false;
  }
  return true;
}

void dump_to(std::string& out, const Json& j, int indent, int depth) {
  const std::string pad(static_cast<std::size_t>(indent * (depth + 1)), ' ');
  const std::string pad_end(static_cast<std::size_t>(indent * depth), ' ');
  switch (j.type()) {
    case Json::value_t::null:
    case Json::value_t::discarded: out += "null"; break;
    case Json::value_t::boolean: out += j.get<bool>() ? "true" : "false"; break;
    case Json::value_t::number_float: out += format_number(j.get<double>()); break;
    case Json::value_t::number_integer: out += std::to_string(j.get<std::int64_t>()); break;
    case Json::value_t::number_unsigned: out += std::to_string(j.get<std::uint64_t>()); break;
    case Json::value_t::string: escape(out, j.get_ref<const std::string&>()); break;
    case Json::value_t::binary: out += j.dump(); break;
    case Json::value_t::array:
      if (j.empty()) {
        out += "[]";
      } else if (is_flat(j)) {  // short rows of numbers stay on one line
        out += '[';
        bool first = true;
        for (const Json& item : j) {
          if (!first) out += ", ";
          first = false;
          dump_to(out, item, indent, depth + 1);
        }
        out += ']';
      } else {
        out += "[\n";
        std::size_t i = 0;
        for (const Json& item : j) {
          out += pad;
          dump_to(out, item, indent, depth + 1);
          out += ++i < j.size() ? ",\n" : "\n";
        }
        out += pad_end + "]";
      }
      break;
    case Json::value_t::object:
      if (j.empty()) {
        out += "{}";
        break;
      }
      out += "{\n";
      std::size_t i = 0;
      for (auto it = j.begin(); it != j.end(); ++it) {
        out += pad;
        escape(out, it.key());
        out += ": ";
        dump_to(out, it.value(), indent, depth + 1);
        out += ++i < j.size() ? ",\n" : "\n";
      }
      out += pad_end + "}";
      break;
  }
}

}  // namespace

std::string dump_json(const Json& j, int indent) {
  std::string out;
  dump_to(out, j, indent, 0);
  out += '\n';
  return out;
}

}  // namespace cellplan
