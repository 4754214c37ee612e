#pragma once

// Reading config values with messages that name the file, the key, the value and the range.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace cbfnav::estimation::internal {

/// Context for messages: "<source>: <key>".
class YamlReader {
 public:
  YamlReader(const YAML::Node& root, std::string source)
      : root_(root), source_(std::move(source)) {}

  const YAML::Node& root() const { return root_; }
  const std::string& source() const { return source_; }

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

  bool Has(const std::string& key) const { return root_[key].IsDefined() && !root_[key].IsNull(); }
  YAML::Node Required(const std::string& key) const;

  double Number(const YAML::Node& node, const std::string& key) const;
  int Integer(const YAML::Node& node, const std::string& key) const;
  std::string String(const YAML::Node& node, const std::string& key) const;
  std::vector<double> Numbers(const YAML::Node& node, const std::string& key) const;
  Eigen::Vector3d Vector3(const YAML::Node& node, const std::string& key) const;
  /// A rotation as [[r00,r01,r02],[...],[...]] (rows) or 9 numbers row-major; checked orthonormal.
  Eigen::Matrix3d Rotation(const YAML::Node& node, const std::string& key) const;

  void CheckRange(double value, double lo, double hi, const std::string& key,
                  const std::string& expected) const;

 private:
  YAML::Node root_;
  std::string source_;
};

/// Parses YAML text, dropping OpenCV FileStorage's "%YAML:1.0" line that yaml-cpp rejects.
YAML::Node ParseYamlText(const std::string& text, const std::string& source);
/// Reads a whole file, or throws ConfigError naming it.
std::string ReadTextFile(const std::string& path);

}  // namespace cbfnav::estimation::internal
