#include "qp_json.h"

#include <array>
#include <string_view>

namespace cbfnav::qp_json {
namespace {

using json = nlohmann::ordered_json;
using solvers::QpStatus;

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
  Eigen::VectorXd row;
  const auto field = [](Eigen::Index i) { return "A[" + std::to_string(i) + "]"; };
  // The shape first: rows x cols is allocated only once the line holds that many numbers, so a
  // short line ([[0, .. 0], 0, .. 0]) cannot ask for gigabytes.
  for (Eigen::Index i = 0; i < rows; ++i) {
    if (!value[i].is_array()) return ReadNumbers(value[i], field(i), &row);
    if (static_cast<Eigen::Index>(value[i].size()) != cols) {
      return field(i) + " has " + std::to_string(value[i].size()) + " entries, A[0] has " +
             std::to_string(cols);
    }
  }
  out->resize(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    if (std::string why = ReadNumbers(value[i], field(i), &row); !why.empty()) return why;
    out->row(i) = row.transpose();
  }
  return {};
}

std::string Malformed(const std::string& line, const char* what) {
  // The parser quotes the bytes it read, which may be invalid UTF-8 that no JSON string may hold
  // (the result line could not be written): those bytes are given as <0xB7>.
  std::string message = "malformed JSON: ";
  for (const char* c = what; *c != '\0'; ++c) {
    const auto byte = static_cast<unsigned char>(*c);
    if (byte < 0x80) {
      message += *c;
    } else {
      static constexpr char kHex[] = "0123456789ABCDEF";
      message += std::string("<0x") + kHex[byte >> 4] + kHex[byte & 0xF] + ">";
    }
  }
  if (line.find("NaN") != std::string::npos || line.find("Infinity") != std::string::npos) {
    message += " (NaN and Infinity are not JSON; inputs must be finite)";
  }
  return message;
}

}  // namespace

std::string ParseProblemLine(const std::string& line, QpProblem* problem, json* id) {
  *id = json();
  json document;
  try {
    document = json::parse(line);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e999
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

json ResultLine(const QpResult& result, const json& id) {
  json line;
  if (!id.is_null()) line["id"] = id;
  const bool solved = result.status == QpStatus::kSolved;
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
  QpResult result;
  result.status = QpStatus::kInvalidInput;
  result.message = message;
  return ResultLine(result, id);
}

}  // namespace cbfnav::qp_json
