// The shared config reader (issue 11): every error names the file, the key path, the value and
// what was expected, and each loader's choice about unknown keys holds.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "cbfnav/config/config_error.h"
#include "cbfnav/config/param_check.h"
#include "cbfnav/config/parameter_map.h"
#include "cbfnav/config/yaml_fields.h"

namespace cbfnav::config {
namespace {

using ::testing::HasSubstr;

// The message of the ConfigError that `read` throws on the fields of `yaml` (file "f.yaml",
// section "plant"), or "(no error)".
std::string ErrorOf(const std::string& yaml, const std::function<void(YamlFields&)>& read) {
  try {
    const YAML::Node root = ParseYaml(yaml, "f.yaml");
    YamlFields top(root, "", "f.yaml");
    YamlFields plant = top.Map("plant");
    read(plant);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ConfigReader, ReadsPresentKeysAndLeavesDefaults) {
  const YAML::Node root = ParseYaml("plant: {mass_kg: 2.5, arms: 4, name: x500}", "f.yaml");
  YamlFields plant(root["plant"], "plant", "f.yaml");
  double mass_kg = 1.0;
  double drag = 0.3;
  int arms = 0;
  std::string name;
  plant.Number("mass_kg", &mass_kg);
  plant.Number("drag", &drag);
  plant.Integer("arms", &arms);
  plant.String("name", &name);
  plant.RejectUnknownKeys();
  EXPECT_EQ(mass_kg, 2.5);
  EXPECT_EQ(drag, 0.3);  // absent: the default stays
  EXPECT_EQ(arms, 4);
  EXPECT_EQ(name, "x500");
}

TEST(ConfigReader, MissingRequiredKeyNamesFileAndKeyPath) {
  EXPECT_EQ(ErrorOf("plant: {arms: 4}", [](YamlFields& f) { f.Require("mass_kg"); }),
            "f.yaml: plant.mass_kg: missing (required)");
  EXPECT_EQ(ErrorOf("plant: {mass_kg: 2}", [](YamlFields& f) { f.Require("mass_kg"); }),
            "(no error)");
}

TEST(ConfigReader, OutOfRangeValueNamesFileKeyValueAndRange) {
  const auto degrees = [](YamlFields& f) {
    double tilt_rad = 0.0;
    f.Degrees("max_tilt_deg", &tilt_rad, 0.0, 90.0);
  };
  EXPECT_EQ(ErrorOf("plant: {max_tilt_deg: 120}", degrees),
            "f.yaml: plant.max_tilt_deg = 120: expected degrees in [0, 90]");
  const auto derived = [](YamlFields& f) {
    double width = 0.0;
    f.Number("width", &width);
    f.CheckRange("width", width, 16, 16384, "an integer in [16, 16384] px");
  };
  EXPECT_EQ(ErrorOf("plant: {width: 8}", derived),
            "f.yaml: plant.width = 8: expected an integer in [16, 16384] px");
  EXPECT_EQ(ErrorOf("plant: {width: 640}", derived), "(no error)");
}

TEST(ConfigReader, WrongTypeNamesFileKeyValueAndTheTypeExpected) {
  EXPECT_EQ(ErrorOf("plant: {mass_kg: heavy}",
                    [](YamlFields& f) {
                      double m = 0.0;
                      f.Number("mass_kg", &m);
                    }),
            "f.yaml: plant.mass_kg = heavy: expected a number");
  EXPECT_EQ(ErrorOf("plant: {arms: 2.5}",
                    [](YamlFields& f) {
                      int arms = 0;
                      f.Integer("arms", &arms);
                    }),
            "f.yaml: plant.arms = 2.5: expected a whole number");
  EXPECT_EQ(ErrorOf("plant: {p_m: [1, 2]}",
                    [](YamlFields& f) {
                      Eigen::Vector3d p;
                      f.Vector("p_m", p);
                    }),
            "f.yaml: plant.p_m = [1, 2]: expected a list of 3 numbers");
  EXPECT_EQ(ErrorOf("plant: {p_m: [1, .inf, 3]}",
                    [](YamlFields& f) {
                      std::vector<double> p;
                      f.Numbers("p_m", &p, 3);
                    }),
            "f.yaml: plant.p_m[1] = .inf: expected a finite number");
  EXPECT_EQ(ErrorOf("plant: {mode: fast}",
                    [](YamlFields& f) {
                      std::string mode;
                      f.OneOf("mode", &mode, {"slow", "steady"});
                    }),
            "f.yaml: plant.mode = fast: expected one of slow, steady");
}

TEST(ConfigReader, NestedListsAndListItemsKeepTheKeyPath) {
  const auto rotation = [](YamlFields& f) {
    Eigen::Matrix3d R;
    f.Rotation("R", &R);
  };
  EXPECT_EQ(ErrorOf("plant: {R: [[1, 0, 0], [0, 1, 0]]}", rotation),
            "f.yaml: plant.R: has 6 numbers: expected 9 (a 3x3 rotation)");
  EXPECT_THAT(ErrorOf("plant: {R: [1, 0, 0, 0, 1, 0, 0, 0, -1]}", rotation),
              HasSubstr("f.yaml: plant.R = [1, 0, 0, 0, 1, 0, 0, 0, -1]: expected a rotation"));
  EXPECT_EQ(ErrorOf("plant: {R: [[0, -1, 0], [1, 0, 0], [0, 0, 1]]}", rotation), "(no error)");
  const auto markers = [](YamlFields& f) {
    for (std::size_t i = 0; i < f.ListSize("markers", "a list"); ++i) {
      YamlFields marker = f.Item("markers", i);
      int id = 0;
      marker.Integer("id", &id);
      marker.CheckRange("id", id, 0, 249, "[0, 249]");
    }
  };
  EXPECT_EQ(ErrorOf("plant: {markers: [{id: 3}, {id: 250}]}", markers),
            "f.yaml: plant.markers[1].id = 250: expected [0, 249]");
}

TEST(ConfigReader, UnknownKeysAreRejectedOnlyWhenTheLoaderAsks) {
  const auto read_mass = [](bool reject) {
    return [reject](YamlFields& f) {
      double m = 0.0;
      f.Number("mass_kg", &m);
      if (reject) f.RejectUnknownKeys();
    };
  };
  const std::string yaml = "plant: {mass_kg: 2, mas_kg: 3}";
  EXPECT_EQ(ErrorOf(yaml, read_mass(true)), "f.yaml: plant.mas_kg: unknown key (known: mass_kg)");
  // A calibration file written by other tools (ROS camera_info) keeps keys nobody reads here.
  EXPECT_EQ(ErrorOf(yaml, read_mass(false)), "(no error)");
}

TEST(ConfigReader, ValidateMessagesAndFilesAreNamed) {
  EXPECT_EQ(ErrorOf("plant: {}",
                    [](YamlFields& f) {
                      f.Check(ParamCheck().InRange("mass_kg", -1.0, 0.1, 10.0).message());
                    }),
            "f.yaml: plant.mass_kg = -1: expected a number in [0.1, 10]");
  EXPECT_EQ(ErrorOf("plant: {}", [](YamlFields& f) { f.Check(ParamCheck().message()); }),
            "(no error)");
  EXPECT_THAT(
      [] { ParseYaml("plant: [1, 2", "broken.yaml"); },
      ::testing::ThrowsMessage<ConfigError>(HasSubstr("broken.yaml: not valid YAML")));
  EXPECT_THAT([] { ReadTextFile("/nonexistent/m.yaml", "the mission config file"); },
              ::testing::ThrowsMessage<ConfigError>(
                  "/nonexistent/m.yaml: cannot open the mission config file"));
  // OpenCV FileStorage's first line is not YAML that yaml-cpp reads; the reader drops it.
  EXPECT_EQ(ParseYaml("%YAML:1.0\nwidth: 640\n", "cv.yaml")["width"].as<int>(), 640);
}

TEST(ConfigReader, PluginParametersNameTheirKeyValueAndRange) {
  const ParameterMap params = {{"gamma", {2.0}}, {"axis", {0.0, 0.0}}, {"typo", {1.0}}};
  const auto error = [&](const std::function<void(ParameterReader&)>& read) -> std::string {
    ParameterReader reader("barrier 'cone'", params);
    try {
      read(reader);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(error([](ParameterReader& r) {
              double gamma = 1.0;
              r.Scalar("gamma", &gamma, 0.0, 1.0);
            }),
            "barrier 'cone': 'gamma' = 2 is outside [0, 1]");
  EXPECT_EQ(error([](ParameterReader& r) {
              Eigen::Vector3d axis;
              r.Vector3("axis", &axis);
            }),
            "barrier 'cone': 'axis' has 2 values, expected 3");
  EXPECT_EQ(error([](ParameterReader& r) {
              double gamma = 1.0;
              r.Scalar("gamma", &gamma, 0.0, 5.0);
              r.RejectUnknownKeys();
            }),
            "barrier 'cone': unknown parameter 'axis'");
}

}  // namespace
}  // namespace cbfnav::config
