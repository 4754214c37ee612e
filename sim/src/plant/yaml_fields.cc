#include "yaml_fields.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cbfnav/core/common/text.h"

namespace cbfnav::sim {
namespace {

std::string Show(const YAML::Node& value) {
  YAML::Emitter out;
  out << YAML::Flow << value;
  return out.c_str();
}

// A map's key as text; YAML allows a list or a map as a key, which no config has.
std::string KeyText(const YAML::Node& key, const std::string& source, const std::string& path) {
  if (key.IsScalar()) return key.Scalar();
  throw std::invalid_argument(source + ": " + (path.empty() ? "(top level)" : path) + ": key " +
                              Show(key) + ": expected a plain name");
}

std::string Join(const std::string& path, const std::string& key) {
  if (path.empty()) return key;
  return key.empty() ? path : path + "." + key;
}

}  // namespace

YamlFields::YamlFields(const YAML::Node& node, std::string path, const std::string& source)
    : node_(node), path_(std::move(path)), source_(source) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) Fail("", node_, "a map of keys");
}

void YamlFields::Fail(const std::string& key, const YAML::Node& value,
                      const std::string& expected) const {
  throw std::invalid_argument(source_ + ": " + Join(path_, key) + " = " + Show(value) + ": expected " +
                              expected);
}

YAML::Node YamlFields::Find(const char* key) {
  used_.insert(key);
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
         "degrees in [" + core::FormatNumber(min_deg) + ", " + core::FormatNumber(max_deg) + "]");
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

void YamlFields::Parameters(const char* key, core::ParameterMap* value) {
  const YAML::Node n = Find(key);
  if (!n) return;
  const std::string expected = "a map of name: number or name: [numbers]";
  if (!n.IsMap()) Fail(key, n, expected);
  core::ParameterMap read;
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
  } catch (const YAML::Exception&) {
    Fail(key, n, "an integer");
  }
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

YamlFields YamlFields::Map(const char* key) {
  return YamlFields(Find(key), Join(path_, key), source_);
}

void YamlFields::RejectUnknownKeys() const {
  if (!node_.IsDefined() || !node_.IsMap()) return;
  for (const auto& entry : node_) {
    const std::string key = KeyText(entry.first, source_, path_);
    if (!used_.count(key)) {
      std::string known;
      for (const std::string& k : used_) known += (known.empty() ? "" : ", ") + k;
      throw std::invalid_argument(source_ + ": " + Join(path_, key) + ": unknown key (known: " +
                                  known + ")");
    }
  }
}

void YamlFields::Check(const std::string& message) const {
  if (!message.empty()) throw std::invalid_argument(source_ + ": " + Join(path_, message));
}

}  // namespace cbfnav::sim
