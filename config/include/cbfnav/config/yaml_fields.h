#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "cbfnav/config/config_error.h"
#include "cbfnav/config/parameter_map.h"

namespace cbfnav::config {

/// The one reader of config files (issue 11): the mission, sim and campaign files, the fault
/// specs, camera calibrations and marker layouts all read through it, so that every error has one
/// form. It reads one YAML map into typed fields, keeping the key path for messages and the keys
/// read. A missing key leaves the default unless Require() asked for it. Every error throws
/// ConfigError "<source>: <path>.<key> = <value>: expected <what>", or
/// "<source>: <path>.<key>: <problem>" where no single value is at fault (a missing key, a list
/// of the wrong length).
///
/// Unknown keys: our own files call RejectUnknownKeys() once every field is read, since a
/// misspelt key must not be silently ignored. A calibration file that other tools write (ROS
/// camera_info carries distortion_model, rectification_matrix, ...) does not call it, and so
/// tolerates the keys it does not read.
class YamlFields {
 public:
  /// `node` must be a map, null or undefined (a missing section reads as empty).
  YamlFields(const YAML::Node& node, std::string path, std::string source);

  /// True when the key is present and not null.
  bool Has(const char* key);
  /// Throws "<key>: missing (required)" unless Has(key).
  void Require(const char* key);

  void Number(const char* key, double* value);
  /// A number that must be finite (.inf and .nan are refused here, not by a later Validate()).
  void FiniteNumber(const char* key, double* value);
  /// A key in degrees stored in radians, checked against [min_deg, max_deg].
  void Degrees(const char* key, double* value_rad, double min_deg, double max_deg);
  void Bool(const char* key, bool* value);
  void String(const char* key, std::string* value);
  /// A string that must be one of `allowed`.
  void OneOf(const char* key, std::string* value, std::initializer_list<const char*> allowed);
  /// A map of scalar values read as strings (e.g. a backend's options).
  void StringMap(const char* key, std::map<std::string, std::string>* value);
  /// A map of named numbers or lists of numbers (e.g. a barrier's parameters).
  void Parameters(const char* key, ParameterMap* value);
  void Seed(const char* key, std::uint64_t* value);
  /// A whole number (ranges are the struct's Validate()'s to check).
  void Integer(const char* key, int* value);
  void Vector(const char* key, Eigen::Ref<Eigen::VectorXd> value);
  /// A vector in degrees (or degrees per second) stored in radians.
  void VectorDegrees(const char* key, Eigen::Ref<Eigen::VectorXd> value_rad);
  /// A list of exactly `count` 3-vectors.
  void VectorList(const char* key, Eigen::Vector3d* values, int count);
  /// Finite numbers, a flat list or nested rows ([[..], [..]], a matrix) read row by row. With
  /// count > 0, there must be exactly that many: "has N numbers: expected <count> <what>".
  void Numbers(const char* key, std::vector<double>* values, std::size_t count = 0,
               const std::string& what = "");
  /// A flat list of numbers (.inf and .nan included: ranges are Validate()'s); anything else
  /// fails naming the whole list, "= <list>: expected <expected>".
  void NumberList(const char* key, std::vector<double>* values, const std::string& expected);
  /// A rotation as 3 rows or 9 numbers row-major, checked orthonormal within 1e-3 with
  /// determinant +1 and re-orthonormalized, so that rounded config values give an exact rotation.
  void Rotation(const char* key, Eigen::Matrix3d* value);
  /// A child map; an absent key gives an empty one.
  YamlFields Map(const char* key);
  /// The number of entries of a list (0 when absent); throws "= <value>: expected <what>" when
  /// the key is not a list.
  std::size_t ListSize(const char* key, const std::string& what);
  /// Entry i of a list of maps, with the key path "<key>[i]".
  YamlFields Item(const char* key, std::size_t i);

  /// "<key> = <value>: expected <expected>" unless lo <= value <= hi, for a value a loader
  /// derived or read (e.g. a matrix entry under a key path of its own).
  void CheckRange(const std::string& key, double value, double lo, double hi,
                  const std::string& expected) const;
  /// Throws for a key that no call read, naming the keys read in the order they were.
  void RejectUnknownKeys() const;
  /// Throws "<source>: <path>.<message>" when message (a Validate() result) is not empty.
  void Check(const std::string& message) const;

  /// Throws "<source>: <path>.<key> = <value>: expected <expected>".
  [[noreturn]] void Fail(const std::string& key, const YAML::Node& value,
                         const std::string& expected) const;
  /// Throws "<source>: <path>.<key>: <problem>".
  [[noreturn]] void Problem(const std::string& key, const std::string& problem) const;

  const std::string& source() const { return source_; }

 private:
  YAML::Node Find(const char* key);
  void ReadVector(const std::string& key, const YAML::Node& n, Eigen::Ref<Eigen::VectorXd> value);
  void ReadNumbers(const std::string& key, const YAML::Node& n, std::vector<double>* values) const;

  YAML::Node node_;
  std::string path_;
  std::string source_;
  std::set<std::string> used_;
  std::vector<std::string> read_order_;  // the known keys as an unknown key's message lists them
};

/// Parses YAML text, dropping OpenCV FileStorage's "%YAML:1.0" line that yaml-cpp rejects, or
/// throws "<source>: not valid YAML: ...".
YAML::Node ParseYaml(const std::string& text, const std::string& source);
/// Reads a whole file, or throws "<path>: cannot open <what>" (e.g. "the mission config file").
std::string ReadTextFile(const std::string& path, const std::string& what);

}  // namespace cbfnav::config
