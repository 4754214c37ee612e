#include "cbfnav/config/yaml_fields.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <Eigen/Geometry>

#include "cbfnav/frames/format.h"

namespace cbfnav::config {
namespace {

std::string Show(const YAML::Node& value) {
  YAML::Emitter out;
  out << YAML::Flow << value;
  return out.c_str();
}

// A map's key as text; YAML allows a list or a map as a key, which no config has.
std::string KeyText(const YAML::Node& key, const std::string& source, const std::string& path) {
  if (key.IsScalar()) return key.Scalar();
  throw ConfigError(source + ": " + (path.empty() ? "(top level)" : path) + ": key " +
                              Show(key) + ": expected a plain name");
}

std::string Join(const std::string& path, const std::string& key) {
  if (path.empty()) return key;
  return key.empty() ? path : path + "." + key;
}

}  // namespace

YamlFields::YamlFields(const YAML::Node& node, std::string path, std::string source)
    : node_(node), path_(std::move(path)), source_(std::move(source)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) Fail("", node_, "a map of keys");
}

void YamlFields::Fail(const std::string& key, const YAML::Node& value,
                      const std::string& expected) const {
  throw ConfigError(source_ + ": " + Join(path_, key) + " = " + Show(value) + ": expected " +
                              expected);
}

void YamlFields::Problem(const std::string& key, const std::string& problem) const {
  throw ConfigError(source_ + ": " + Join(path_, key) + ": " + problem);
}

bool YamlFields::Has(const char* key) {
  const YAML::Node n = Find(key);
  return n.IsDefined() && !n.IsNull();
}

void YamlFields::Require(const char* key) {
  if (!Has(key)) Problem(key, "missing (required)");
}

YAML::Node YamlFields::Find(const char* key) {
  if (used_.insert(key).second) read_order_.push_back(key);
  if (!node_.IsDefined() || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  // The const operator[] looks up; the non-const one would insert a null entry.
  const YAML::Node& node = node_;
  return node[key];
}

void YamlFields::Number(const char* key, double* value) {
  const YAML::Node n = Find(key);
  if (!n) return;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
    *value = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, n, "a number");
  }
}

void YamlFields::FiniteNumber(const char* key, double* value) {
  const YAML::Node n = Find(key);
  if (!n) return;
  double read = 0.0;
  Number(key, &read);
  if (!std::isfinite(read)) Fail(key, n, "a finite number");
  *value = read;
}

void YamlFields::Degrees(const char* key, double* value_rad, double min_deg, double max_deg) {
  const YAML::Node n = Find(key);
  if (!n) return;
  double deg = 0.0;
  try {
    deg = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, n, "a number of degrees");
  }
  if (!std::isfinite(deg) || deg < min_deg || deg > max_deg) {
    Fail(key, n,
         "degrees in [" + FormatNumber(min_deg) + ", " + FormatNumber(max_deg) + "]");
  }
  *value_rad = deg * std::numbers::pi / 180.0;
}

void YamlFields::Bool(const char* key, bool* value) {
  const YAML::Node n = Find(key);
  if (!n) return;
  try {
    *value = n.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, n, "true or false");
  }
}

void YamlFields::String(const char* key, std::string* value) {
  const YAML::Node n = Find(key);
  if (!n) return;
  if (!n.IsScalar()) Fail(key, n, "a string");
  *value = n.as<std::string>();
}

void YamlFields::OneOf(const char* key, std::string* value,
                       std::initializer_list<const char*> allowed) {
  const YAML::Node n = Find(key);
  if (!n) return;
  std::string choices;
  for (const char* a : allowed) {
    choices += (choices.empty() ? "" : ", ") + std::string(a);
    if (n.IsScalar() && n.as<std::string>() == a) {
      *value = a;
      return;
    }
  }
  Fail(key, n, "one of " + choices);
}

void YamlFields::StringMap(const char* key, std::map<std::string, std::string>* value) {
  const YAML::Node n = Find(key);
  if (!n) return;
  if (!n.IsMap()) Fail(key, n, "a map of key: value");
  for (const auto& entry : n) {
    if (!entry.second.IsScalar()) Fail(key, n, "a map of scalar values");
    (*value)[KeyText(entry.first, source_, Join(path_, key))] = entry.second.Scalar();
  }
}

void YamlFields::Parameters(const char* key, ParameterMap* value) {
  const YAML::Node n = Find(key);
  if (!n) return;
  const std::string expected = "a map of name: number or name: [numbers]";
  if (!n.IsMap()) Fail(key, n, expected);
  ParameterMap read;
  for (const auto& entry : n) {
    const std::string name = KeyText(entry.first, source_, Join(path_, key));
    std::vector<double>& numbers = read[name];
    try {
      if (entry.second.IsScalar()) {
        numbers.push_back(entry.second.as<double>());
      } else if (entry.second.IsSequence() && entry.second.size() > 0) {
        for (const auto& item : entry.second) numbers.push_back(item.as<double>());
      } else {
        throw YAML::Exception(YAML::Mark(), "not numbers");
      }
    } catch (const YAML::Exception&) {
      Fail(std::string(key) + "." + name, entry.second, "a number or a list of numbers");
    }
  }
  *value = std::move(read);
}

void YamlFields::Seed(const char* key, std::uint64_t* value) {
  const YAML::Node n = Find(key);
  if (!n) return;
  try {
    *value = n.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    Fail(key, n, "a non-negative integer");
  }
}

void YamlFields::Integer(const char* key, int* value) {
  const YAML::Node n = Find(key);
  if (!n) return;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
    *value = n.as<int>();
    return;
  } catch (const YAML::Exception&) {
  }
  // A whole number written as one ("640.0", as calibration tools may write it) is one too.
  double number = 0.0;
  try {
    number = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, n, "a whole number");
  }
  if (!(number == std::floor(number) && std::abs(number) <= 1e9)) Fail(key, n, "a whole number");
  *value = static_cast<int>(number);
}

void YamlFields::Vector(const char* key, Eigen::Ref<Eigen::VectorXd> value) {
  if (const YAML::Node n = Find(key)) ReadVector(key, n, value);
}

void YamlFields::VectorDegrees(const char* key, Eigen::Ref<Eigen::VectorXd> value_rad) {
  if (const YAML::Node n = Find(key)) {
    ReadVector(key, n, value_rad);
    value_rad *= std::numbers::pi / 180.0;
  }
}

void YamlFields::VectorList(const char* key, Eigen::Vector3d* values, int count) {
  const YAML::Node n = Find(key);
  if (!n) return;
  if (!n.IsSequence() || n.size() != static_cast<std::size_t>(count)) {
    Fail(key, n, "a list of " + std::to_string(count) + " [x, y, z] lists");
  }
  for (int i = 0; i < count; ++i) {
    ReadVector(std::string(key) + "[" + std::to_string(i) + "]", n[i], values[i]);
  }
}

void YamlFields::ReadVector(const std::string& key, const YAML::Node& n,
                            Eigen::Ref<Eigen::VectorXd> value) {
  const std::string expected = "a list of " + std::to_string(value.size()) + " numbers";
  if (!n.IsSequence() || n.size() != static_cast<std::size_t>(value.size())) {
    Fail(key, n, expected);
  }
  try {
    for (Eigen::Index i = 0; i < value.size(); ++i) value[i] = n[i].as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, n, expected);
  }
}

void YamlFields::Numbers(const char* key, std::vector<double>* values, std::size_t count,
                         const std::string& what) {
  const YAML::Node n = Find(key);
  if (!n) return;
  std::vector<double> read;
  ReadNumbers(key, n, &read);
  if (count > 0 && read.size() != count) {
    Problem(key, "has " + std::to_string(read.size()) + " numbers: expected " +
                     std::to_string(count) + (what.empty() ? "" : " " + what));
  }
  *values = std::move(read);
}

void YamlFields::ReadNumbers(const std::string& key, const YAML::Node& n,
                             std::vector<double>* values) const {
  if (!n.IsSequence()) Fail(key, n, "a list of numbers");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string item = key + "[" + std::to_string(i) + "]";
    if (n[i].IsSequence()) {  // nested rows, e.g. a matrix written as [[..],[..]]
      ReadNumbers(item, n[i], values);
      continue;
    }
    double v = 0.0;
    try {
      if (!n[i].IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
      v = n[i].as<double>();
    } catch (const YAML::Exception&) {
      Fail(item, n[i], "a number");
    }
    if (!std::isfinite(v)) Fail(item, n[i], "a finite number");
    values->push_back(v);
  }
}

void YamlFields::NumberList(const char* key, std::vector<double>* values,
                            const std::string& expected) {
  const YAML::Node n = Find(key);
  if (!n) return;
  if (!n.IsSequence()) Fail(key, n, expected);
  std::vector<double> read;
  for (const YAML::Node& item : n) {
    try {
      if (!item.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
      read.push_back(item.as<double>());
    } catch (const YAML::Exception&) {
      Fail(key, n, expected);
    }
  }
  *values = std::move(read);
}

void YamlFields::Rotation(const char* key, Eigen::Matrix3d* value) {
  const YAML::Node n = Find(key);
  if (!n) return;
  std::vector<double> v;
  Numbers(key, &v, 9, "(a 3x3 rotation)");
  Eigen::Matrix3d R;
  R << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (orthogonality > 1e-3 || R.determinant() < 0.0) {
    Fail(key, n, "a rotation matrix (orthonormal within 1e-3, determinant +1)");
  }
  *value = Eigen::Quaterniond(R).normalized().toRotationMatrix();
}

YamlFields YamlFields::Map(const char* key) {
  return YamlFields(Find(key), Join(path_, key), source_);
}

std::size_t YamlFields::ListSize(const char* key, const std::string& what) {
  const YAML::Node n = Find(key);
  if (!n) return 0;
  if (!n.IsSequence()) Fail(key, n, what);
  return n.size();
}

YamlFields YamlFields::Item(const char* key, std::size_t i) {
  const YAML::Node n = Find(key);
  const std::string path = Join(path_, std::string(key) + "[" + std::to_string(i) + "]");
  if (!n || !n.IsSequence() || i >= n.size()) return YamlFields(YAML::Node(), path, source_);
  return YamlFields(n[i], path, source_);
}

void YamlFields::CheckRange(const std::string& key, double value, double lo, double hi,
                            const std::string& expected) const {
  if (!(value >= lo && value <= hi)) {
    throw ConfigError(source_ + ": " + Join(path_, key) + " = " + FormatNumber(value) +
                      ": expected " + expected);
  }
}

void YamlFields::RejectUnknownKeys() const {
  if (!node_.IsDefined() || !node_.IsMap()) return;
  for (const auto& entry : node_) {
    const std::string key = KeyText(entry.first, source_, path_);
    if (!used_.count(key)) {
      std::string known;
      for (const std::string& k : read_order_) known += (known.empty() ? "" : ", ") + k;
      throw ConfigError(source_ + ": " + Join(path_, key) + ": unknown key (known: " +
                                  known + ")");
    }
  }
}

void YamlFields::Check(const std::string& message) const {
  if (!message.empty()) throw ConfigError(source_ + ": " + Join(path_, message));
}

YAML::Node ParseYaml(const std::string& text, const std::string& source) {
  std::string cleaned = text;
  if (cleaned.rfind("%YAML:", 0) == 0) cleaned.erase(0, cleaned.find('\n'));
  try {
    return YAML::Load(cleaned);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": not valid YAML: " + e.what());
  }
}

std::string ReadTextFile(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open " + what);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

}  // namespace cbfnav::config
