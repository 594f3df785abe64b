// The outputs' JSON: nlohmann::ordered_json documents (keys in insertion order, so the
// same plan prints the same bytes), written by dump_json in cellplan's layout.
#pragma once

#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace cellplan {

using Json = nlohmann::ordered_json;

/// The document as text: objects and nested arrays one item per line (indent spaces per
/// level; 0: one line), arrays of scalars on one line, numbers as the shortest decimal
/// that reads back as the same double (non-finite ones as null), a final newline.
std::string dump_json(const Json& j, int indent = 2);

/// Shortest decimal that reads back as the same double; "null" for NaN/inf.
std::string format_number(double x);

}  // namespace cellplan

namespace nlohmann {
/// A joint vector (or any Eigen vector of doubles) is an array of numbers.
template <>
struct adl_serializer<Eigen::VectorXd> {
  template <typename BasicJson>
  static void to_json(BasicJson& j, const Eigen::VectorXd& v) {
    j = BasicJson::array();
    for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v[i]);
  }
};
}  // namespace nlohmann
