# The one config reader (issue 11): YamlFields, the typed reader of a YAML map that every loader
# uses (mission, sim, campaign, faults, camera calibrations, marker layouts); ParameterReader, the
# same for the named parameters of a plug-in; ParamCheck, the range checks of every Validate().
# Below estimation and core, and linking only yaml-cpp and Eigen, so that marker estimation reads
# its files without linking a QP solver.
cbfnav_add_library(config
  SOURCES
    src/yaml_fields.cc
    src/parameter_map.cc
    src/param_check.cc
  PUBLIC_LIBS cbfnav::frames Eigen3::Eigen yaml-cpp)
