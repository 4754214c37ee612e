#include "yaml_checks.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "cbfnav/estimation/config_error.h"

namespace cbfnav::estimation::internal {
namespace {

std::string Show(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "(missing)";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  std::ostringstream out;
  out << YAML::Dump(node);
  std::string s = out.str();
  for (char& c : s) c = (c == '\n') ? ' ' : c;
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

}  // namespace

void YamlReader::Fail(const std::string& key, const std::string& what) const {
  throw ConfigError(source_ + ": " + key + ": " + what);
}

YAML::Node YamlReader::Required(const std::string& key) const {
  if (!Has(key)) Fail(key, "missing (required)");
  return root_[key];
}

double YamlReader::Number(const YAML::Node& node, const std::string& key) const {
  if (!node.IsDefined() || node.IsNull()) Fail(key, "missing, expected a number");
  if (!node.IsScalar()) Fail(key, "= " + Show(node) + ": expected a number");
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "= " + Show(node) + ": expected a number");
  }
  if (!std::isfinite(value)) Fail(key, "= " + Show(node) + ": expected a finite number");
  return value;
}

int YamlReader::Integer(const YAML::Node& node, const std::string& key) const {
  const double value = Number(node, key);
  if (value != std::floor(value) || std::abs(value) > 1e9) {
    Fail(key, "= " + Show(node) + ": expected an integer");
  }
  return static_cast<int>(value);
}

std::string YamlReader::String(const YAML::Node& node, const std::string& key) const {
  if (!node.IsDefined() || node.IsNull()) Fail(key, "missing, expected a string");
  if (!node.IsScalar()) Fail(key, "= " + Show(node) + ": expected a string");
  return node.Scalar();
}

std::vector<double> YamlReader::Numbers(const YAML::Node& node, const std::string& key) const {
  if (!node.IsDefined() || node.IsNull()) Fail(key, "missing, expected a list of numbers");
  if (!node.IsSequence()) Fail(key, "= " + Show(node) + ": expected a list of numbers");
  std::vector<double> values;
  for (std::size_t i = 0; i < node.size(); ++i) {
    if (node[i].IsSequence()) {  // nested rows, e.g. a matrix written as [[..],[..]]
      for (double v : Numbers(node[i], key + "[" + std::to_string(i) + "]")) values.push_back(v);
    } else {
      values.push_back(Number(node[i], key + "[" + std::to_string(i) + "]"));
    }
  }
  return values;
}

Eigen::Vector3d YamlReader::Vector3(const YAML::Node& node, const std::string& key) const {
  const std::vector<double> v = Numbers(node, key);
  if (v.size() != 3) {
    Fail(key, "has " + std::to_string(v.size()) + " numbers: expected 3 ([x, y, z])");
  }
  return {v[0], v[1], v[2]};
}

Eigen::Matrix3d YamlReader::Rotation(const YAML::Node& node, const std::string& key) const {
  const std::vector<double> v = Numbers(node, key);
  if (v.size() != 9) {
    Fail(key, "has " + std::to_string(v.size()) + " numbers: expected a 3x3 rotation (9)");
  }
  Eigen::Matrix3d R;
  R << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (orthogonality > 1e-3 || R.determinant() < 0.0) {
    Fail(key, "= " + Show(node) +
                  ": expected a rotation matrix (orthonormal within 1e-3, determinant +1)");
  }
  // Re-orthonormalize so that rounded config values give an exact rotation.
  return Eigen::Quaterniond(R).normalized().toRotationMatrix();
}

void YamlReader::CheckRange(double value, double lo, double hi, const std::string& key,
                            const std::string& expected) const {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream out;
    out << "= " << value << ": expected " << expected;
    Fail(key, out.str());
  }
}

YAML::Node ParseYamlText(const std::string& text, const std::string& source) {
  std::string cleaned = text;
  if (cleaned.rfind("%YAML:", 0) == 0) cleaned.erase(0, cleaned.find('\n'));
  try {
    return YAML::Load(cleaned);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": not valid YAML: " + e.what());
  }
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the file");
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

}  // namespace cbfnav::estimation::internal
