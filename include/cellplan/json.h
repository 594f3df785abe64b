// A small JSON document type for the outputs: insertion-ordered objects and
// shortest round-trip number formatting, so the same plan prints the same bytes.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace cellplan {

class Json {
 public:
  enum class Kind { kNull, kBool, kNumber, kInteger, kString, kArray, kObject };

  Json() = default;
  Json(bool b) : kind_(Kind::kBool), bool_(b) {}                                  // NOLINT
  Json(double x) : kind_(Kind::kNumber), number_(x) {}                            // NOLINT
  Json(int i) : kind_(Kind::kInteger), integer_(i) {}                             // NOLINT
  Json(long long i) : kind_(Kind::kInteger), integer_(i) {}                       // NOLINT
  Json(std::size_t i) : kind_(Kind::kInteger), integer_(static_cast<long long>(i)) {}  // NOLINT
  Json(const char* s) : kind_(Kind::kString), string_(s) {}                       // NOLINT
  Json(std::string s) : kind_(Kind::kString), string_(std::move(s)) {}            // NOLINT
  Json(const Eigen::VectorXd& v);                                                // NOLINT

  static Json array();
  static Json object();
  template <typename T>
  static Json array_of(const std::vector<T>& items) {
    Json a = array();
    for (const T& x : items) a.push(Json(x));
    return a;
  }

  /// Appends to an array.
  Json& push(Json value);
  /// Sets a key of an object (appends; keys keep insertion order).
  Json& set(const std::string& key, Json value);

  Kind kind() const { return kind_; }
  std::string dump(int indent = 2) const;

 private:
  void dump_to(std::string& out, int indent, int depth) const;
  bool is_flat() const;

  Kind kind_ = Kind::kNull;
  bool bool_ = false;
  double number_ = 0.0;
  long long integer_ = 0;
  std::string string_;
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> members_;
};

/// Shortest decimal that reads back as the same double; "null" for NaN/inf.
std::string format_number(double x);

}  // namespace cellplan
