#pragma once

#include <cstdint>
#include <initializer_list>
#include <map>
#include <set>
#include <string>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "cbfnav/core/common/parameter_map.h"

namespace cbfnav::sim {

/// Reads one YAML map into typed fields, keeping the key path for error messages and the keys
/// read so that unknown ones are rejected. Missing keys leave the defaults. Every error throws
/// std::invalid_argument "<source>: <path>.<key> = <value>: expected <what>".
class YamlFields {
 public:
  YamlFields(const YAML::Node& node, std::string path, const std::string& source);

  void Number(const char* key, double* value);
  /// A key in degrees stored in radians, checked against [min_deg, max_deg].
  void Degrees(const char* key, double* value_rad, double min_deg, double max_deg);
  void Bool(const char* key, bool* value);
  void String(const char* key, std::string* value);
  /// A string that must be one of `allowed`.
  void OneOf(const char* key, std::string* value, std::initializer_list<const char*> allowed);
  /// A map of scalar values read as strings (e.g. a backend's options).
  void StringMap(const char* key, std::map<std::string, std::string>* value);
  /// A map of named numbers or lists of numbers (e.g. a barrier's parameters).
  void Parameters(const char* key, core::ParameterMap* value);
  void Seed(const char* key, std::uint64_t* value);
  /// A whole number (ranges are the struct's Validate()'s to check).
  void Integer(const char* key, int* value);
  void Vector(const char* key, Eigen::Ref<Eigen::VectorXd> value);
  /// A vector in degrees (or degrees per second) stored in radians.
  void VectorDegrees(const char* key, Eigen::Ref<Eigen::VectorXd> value_rad);
  /// A list of exactly `count` 3-vectors.
  void VectorList(const char* key, Eigen::Vector3d* values, int count);
  /// A child map; an absent key gives an empty one.
  YamlFields Map(const char* key);

  /// Throws for a key that no call read.
  void RejectUnknownKeys() const;

  /// Throws "<source>: <path>.<message>" when message (a Validate() result) is not empty.
  void Check(const std::string& message) const;


 private:
  [[noreturn]] void Fail(const std::string& key, const YAML::Node& value,
                         const std::string& expected) const;
  YAML::Node Find(const char* key);
  void ReadVector(const std::string& key, const YAML::Node& n, Eigen::Ref<Eigen::VectorXd> value);

  YAML::Node node_;
  std::string path_;
  const std::string& source_;
  std::set<std::string> used_;
};

}  // namespace cbfnav::sim
