#include "qp_json.h"

#include <array>
#include <string_view>

namespace cbfnav::apps {
namespace {

using json = nlohmann::ordered_json;

constexpr std::array<std::string_view, 5> kKeys = {"u_nom", "A", "b", "lo", "hi"};

std::string TypeName(const json& value) { return value.is_null() ? "null" : value.type_name(); }

// Reads an array of numbers into *out; `field` names it in the message ("u_nom", "A[1]").
std::string ReadNumbers(const json& value, const std::string& field, Eigen::VectorXd* out) {
  if (!value.is_array()) return field + " is " + TypeName(value) + ", expected an array of numbers";
  out->resize(static_cast<Eigen::Index>(value.size()));
  for (size_t i = 0; i < value.size(); ++i) {
    const json& entry = value[i];
    if (!entry.is_number()) {
      std::string message =
          field + "[" + std::to_string(i) + "] is " + TypeName(entry) + ", expected a number";
      if (entry.is_null()) message += " (JSON has no NaN or Infinity; inputs must be finite)";
      return message;
    }
    (*out)[static_cast<Eigen::Index>(i)] = entry.get<double>();
  }
  return {};
}

std::string ReadRows(const json& value, Eigen::Index num_vars, Eigen::MatrixXd* out) {
  if (!value.is_array()) return "A is " + TypeName(value) + ", expected an array of rows";
  const auto rows = static_cast<Eigen::Index>(value.size());
  Eigen::Index cols = num_vars;  // an empty A has m = 0 rows of n columns
  if (rows > 0 && value[0].is_array()) cols = static_cast<Eigen::Index>(value[0].size());
  out->resize(rows, cols);
  Eigen::VectorXd row;
  for (Eigen::Index i = 0; i < rows; ++i) {
    const std::string field = "A[" + std::to_string(i) + "]";
    if (std::string why = ReadNumbers(value[i], field, &row); !why.empty()) return why;
    if (row.size() != cols) {
      return field + " has " + std::to_string(row.size()) + " entries, A[0] has " +
             std::to_string(cols);
    }
    out->row(i) = row.transpose();
  }
  return {};
}

std::string Malformed(const std::string& line, const char* what) {
  std::string message = std::string("malformed JSON: ") + what;
  if (line.find("NaN") != std::string::npos || line.find("Infinity") != std::string::npos) {
    message += " (NaN and Infinity are not JSON; inputs must be finite)";
  }
  return message;
}

}  // namespace

std::string ParseProblemLine(const std::string& line, solvers::QpProblem* problem, json* id) {
  *id = json();
  json document;
  try {
    document = json::parse(line);
  } catch (const json::parse_error& e) {
    return Malformed(line, e.what());
  }
  if (!document.is_object()) {
    return "expected an object {\"u_nom\": [..], \"A\": [[..]], \"b\": [..], \"lo\": [..], "
           "\"hi\": [..]}, got " +
           TypeName(document);
  }
  if (const auto it = document.find("id"); it != document.end()) *id = *it;
  for (const auto& [key, value] : document.items()) {
    if (key == "id") continue;
    bool known = false;
    for (std::string_view k : kKeys) known = known || key == k;
    if (!known)
      return "unknown key \"" + key + "\" (expected u_nom, A, b, lo, hi and optionally id)";
  }
  for (std::string_view key : kKeys) {
    if (!document.contains(key)) return "missing key \"" + std::string(key) + "\"";
  }
  std::string why = ReadNumbers(document["u_nom"], "u_nom", &problem->u_nom);
  if (why.empty()) why = ReadNumbers(document["b"], "b", &problem->b);
  if (why.empty()) why = ReadNumbers(document["lo"], "lo", &problem->lo);
  if (why.empty()) why = ReadNumbers(document["hi"], "hi", &problem->hi);
  if (why.empty()) why = ReadRows(document["A"], problem->u_nom.size(), &problem->A);
  return why;
}

json ResultLine(const solvers::QpResult& result, const json& id) {
  json line;
  if (!id.is_null()) line["id"] = id;
  const bool solved = result.status == solvers::QpStatus::kSolved;
  line["u"] = json::array();
  if (solved) {
    for (Eigen::Index j = 0; j < result.u.size(); ++j) line["u"].push_back(result.u[j]);
  }
  line["status"] = std::string(solvers::ToString(result.status));
  line["iterations"] = result.iterations;
  line["solve_time_s"] = result.solve_time_s;
  line["objective"] = solved ? json(result.objective) : json();
  line["message"] = result.message;
  return line;
}

json InvalidInputLine(const std::string& message, const json& id) {
  solvers::QpResult result;
  result.status = solvers::QpStatus::kInvalidInput;
  result.message = message;
  return ResultLine(result, id);
}

}  // namespace cbfnav::apps
