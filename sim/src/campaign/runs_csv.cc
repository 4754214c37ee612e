#include "cbfnav/sim/campaign/runs_csv.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <istream>
#include <limits>
#include <numbers>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "csv_text.h"

namespace cbfnav::sim {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// The CSV columns: name, writer and reader of one RunOutcome field.
struct Column {
  std::string name;
  std::function<double(const RunOutcome&)> get;
  std::function<void(RunOutcome&, double)> set;
  bool optional = false;  ///< older runs.csv files lack it: reading leaves the default
  std::string degrees_name;  ///< its name in older files, which wrote it in degrees
};

std::vector<Column> NumericColumns() {
  std::vector<Column> c;
  // `member` is a generic lambda giving the field of a const or a mutable RunOutcome.
  const auto field = [&c](std::string name, auto member) {
    Column column;
    column.name = std::move(name);
    column.get = [member](const RunOutcome& r) { return member(r); };
    column.set = [member](RunOutcome& r, double v) { member(r) = v; };
    c.push_back(std::move(column));
  };
  field("wind_speed_mps", [](auto& r) -> auto& { return r.inputs.wind_speed_mps; });
  // Angles in radians: a degree column reads back only within an ulp.
  field("wind_direction_rad", [](auto& r) -> auto& { return r.inputs.wind_direction_rad; });
  c.back().degrees_name = "wind_direction_deg";
  field("mass_scale", [](auto& r) -> auto& { return r.inputs.mass_scale; });
  field("inertia_scale", [](auto& r) -> auto& { return r.inputs.inertia_scale; });
  field("drag_scale", [](auto& r) -> auto& { return r.inputs.drag_scale; });
  field("noise_sigma_dn", [](auto& r) -> auto& { return r.inputs.noise_sigma_dn; });
  field("latency_s", [](auto& r) -> auto& { return r.inputs.latency_s; });
  const std::size_t first_camera_column = c.size();
  field("exposure_s", [](auto& r) -> auto& { return r.inputs.exposure_s; });
  field("optics_blur_px", [](auto& r) -> auto& { return r.inputs.optics_blur_px; });
  field("focal_length_error", [](auto& r) -> auto& { return r.inputs.focal_length_error; });
  field("principal_dx_px", [](auto& r) -> auto& { return r.inputs.principal_point_offset_px.x(); });
  field("principal_dy_px", [](auto& r) -> auto& { return r.inputs.principal_point_offset_px.y(); });
  for (int axis = 0; axis < 3; ++axis) {
    field(std::string("camera_d") + "xyz"[axis] + "_D_m",
          [axis](auto& r) -> auto& { return r.inputs.camera_position_error_D_m[axis]; });
  }
  for (int axis = 0; axis < 3; ++axis) {
    field(std::string("camera_rot") + "xyz"[axis] + "_D_rad",
          [axis](auto& r) -> auto& { return r.inputs.camera_rotation_error_D_rad[axis]; });
  }
  field("frame_drop_probability", [](auto& r) -> auto& { return r.inputs.frame_drop_probability; });
  for (std::size_t k = first_camera_column; k < c.size(); ++k) c[k].optional = true;
  field("target_dx_W_m", [](auto& r) -> auto& { return r.inputs.target_offset_W_m.x(); });
  field("target_dy_W_m", [](auto& r) -> auto& { return r.inputs.target_offset_W_m.y(); });
  field("target_dyaw_rad", [](auto& r) -> auto& { return r.inputs.target_yaw_offset_rad; });
  c.back().degrees_name = "target_dyaw_deg";
  field("start_x_W_m", [](auto& r) -> auto& { return r.inputs.start_xy_W_m.x(); });
  field("start_y_W_m", [](auto& r) -> auto& { return r.inputs.start_xy_W_m.y(); });
  const std::size_t first_geometry_column = c.size();
  field("target_distance_m", [](auto& r) -> auto& { return r.inputs.target_distance_m; });
  field("target_bearing_rad", [](auto& r) -> auto& { return r.inputs.target_bearing_rad; });
  field("apriori_direction_rad", [](auto& r) -> auto& { return r.inputs.apriori_direction_rad; });
  field("gust_peak_mps", [](auto& r) -> auto& { return r.inputs.gust_peak_mps; });
  field("gust_duration_s", [](auto& r) -> auto& { return r.inputs.gust_duration_s; });
  field("gust_delay_s", [](auto& r) -> auto& { return r.inputs.gust_delay_s; });
  field("gust_direction_rad", [](auto& r) -> auto& { return r.inputs.gust_direction_rad; });
  for (std::size_t k = first_geometry_column; k < c.size(); ++k) c[k].optional = true;
  field("landing_error_m", [](auto& r) -> auto& { return r.landing_error_m; });
  field("touchdown_speed_mps", [](auto& r) -> auto& { return r.touchdown_speed_mps; });
  field("mission_time_s", [](auto& r) -> auto& { return r.mission_time_s; });
  const std::size_t first_issue12_column = c.size();
  field("nav_position_error_m", [](auto& r) -> auto& { return r.nav_position_error_m; });
  field("nav_velocity_error_mps", [](auto& r) -> auto& { return r.nav_velocity_error_mps; });
  field("pose_lost_s", [](auto& r) -> auto& { return r.pose_lost_s; });
  for (std::size_t k = first_issue12_column; k < c.size(); ++k) c[k].optional = true;
  const auto map_column = [&c](std::string name, std::map<std::string, double> RunOutcome::*map,
                               std::string key) {
    c.push_back({std::move(name),
                 [map, key](const RunOutcome& r) {
                   const auto it = (r.*map).find(key);
                   return it == (r.*map).end() ? std::numeric_limits<double>::quiet_NaN()
                                               : it->second;
                 },
                 [map, key](RunOutcome& r, double v) {
                   if (!std::isnan(v)) (r.*map)[key] = v;
                 },
                 false, {}});
  };
  for (const char* p : kBarrierVPhases) {
    map_column(std::string("min_h_v_") + p, &RunOutcome::min_h, std::string("h_v_") + p);
  }
  for (const char* p : kBarrierDPhases) {
    map_column(std::string("min_h_d_") + p, &RunOutcome::min_h, std::string("h_d_") + p);
  }
  for (const char* p : kTimedPhases) {
    map_column(std::string("time_") + p + "_s", &RunOutcome::phase_time_s, p);
  }
  // Columns that files before issue 10 lack.
  const std::size_t first_issue10_column = c.size();
  field("max_altitude_m", [](auto& r) -> auto& { return r.max_altitude_m; });
  c.push_back({"target_reachable",
               [](const RunOutcome& r) {
                 return r.target_reachable ? (*r.target_reachable ? 1.0 : 0.0)
                                           : std::numeric_limits<double>::quiet_NaN();
               },
               [](RunOutcome& r, double v) {
                 if (!std::isnan(v)) r.target_reachable = v != 0.0;
               },
               false, {}});
  for (const char* p : kBarrierVPhases) {
    map_column(std::string("base_markers_out_") + p + "_s", &RunOutcome::markers_out_s,
               std::string("base_") + p);
  }
  for (const char* p : kBarrierDPhases) {
    map_column(std::string("target_markers_out_") + p + "_s", &RunOutcome::markers_out_s,
               std::string("target_") + p);
  }
  for (const char* p : kTimedPhases) {
    map_column(std::string("pose_lost_") + p + "_s", &RunOutcome::pose_lost_by_phase_s, p);
  }
  for (std::size_t k = first_issue10_column; k < c.size(); ++k) c[k].optional = true;
  return c;
}

// The text columns at the end of a row; files before issue 10 lack `error`.
constexpr const char* kTextColumns[] = {"outcome", "success", "cause", "error"};
constexpr std::size_t kOlderTextColumns = 3;

}  // namespace

void WriteRunsCsvHeader(std::ostream& out) {
  out << "index,seed";
  for (const Column& c : NumericColumns()) out << "," << c.name;
  for (const char* text : kTextColumns) out << "," << text;
  out << "\n";
}

void WriteRunsCsvRow(const RunOutcome& r, std::ostream& out) {
  static const std::vector<Column> columns = NumericColumns();
  const auto precision = out.precision(std::numeric_limits<double>::max_digits10);
  out << r.index << "," << r.inputs.seed;
  for (const Column& c : columns) out << "," << c.get(r);
  out << "," << CsvField(r.outcome) << "," << (r.success ? 1 : 0) << "," << CsvField(r.cause)
      << "," << CsvField(r.error) << "\n";
  out.precision(precision);
}

void WriteRunsCsv(const std::vector<RunOutcome>& runs, std::ostream& out) {
  WriteRunsCsvHeader(out);
  for (const RunOutcome& r : runs) WriteRunsCsvRow(r, out);
}

std::vector<RunOutcome> ReadRunsCsv(std::istream& in, const std::string& source) {
  const std::vector<Column> columns = NumericColumns();
  int lines = 0;
  const auto fail = [&source](int number, const std::string& what) {
    throw std::invalid_argument(source + ": line " + std::to_string(number) + ": " + what);
  };
  const auto read = [&](std::vector<std::string>* cells) {
    try {
      return ReadCsvRecord(in, cells, &lines);
    } catch (const std::invalid_argument& e) {
      fail(lines, e.what());
    }
    return false;
  };
  std::vector<std::string> header;
  read(&header);
  const std::size_t want = header.size();
  const std::size_t texts =
      want > 0 && header.back() == kTextColumns[kOlderTextColumns] ? kOlderTextColumns + 1
                                                                   : kOlderTextColumns;
  bool texts_match = want >= texts + 2;
  for (std::size_t k = 0; texts_match && k < texts; ++k) {
    texts_match = header[want - texts + k] == kTextColumns[k];
  }
  if (!texts_match || header[0] != "index" || header[1] != "seed") {
    fail(1, "not a runs.csv header (index,seed,...,outcome,success,cause[,error])");
  }
  // Cell k + 2 of a row goes to column_of[k] (times scale_of[k]: older files' degrees); every
  // column the file lacks must be optional.
  std::vector<const Column*> column_of;
  std::vector<double> scale_of;
  std::set<std::string> seen;
  for (std::size_t k = 2; k + texts < want; ++k) {
    const auto it = std::find_if(columns.begin(), columns.end(), [&](const Column& c) {
      return c.name == header[k] || c.degrees_name == header[k];
    });
    if (it == columns.end()) fail(1, "unknown column '" + header[k] + "'");
    if (!seen.insert(it->name).second) fail(1, "column '" + header[k] + "' twice");
    column_of.push_back(&*it);
    scale_of.push_back(it->name == header[k] ? 1.0 : 1.0 / kDegPerRad);
  }
  for (const Column& c : columns) {
    if (!c.optional && !seen.count(c.name)) fail(1, "no column '" + c.name + "'");
  }
  std::vector<RunOutcome> runs;
  std::vector<std::string> cells;
  while (read(&cells)) {
    const int number = lines;
    if (cells.size() == 1 && cells[0].empty()) continue;  // an empty line
    if (cells.size() != want) {
      fail(number, std::to_string(cells.size()) + " cells: expected " + std::to_string(want));
    }
    RunOutcome r;
    std::string at = "index or seed";  // what is being read, for the message
    try {
      r.index = std::stoi(cells[0]);
      r.inputs.seed = std::stoull(cells[1]);
      for (std::size_t k = 0; k < column_of.size(); ++k) {
        at = column_of[k]->name;
        const std::string& cell = cells[k + 2];
        column_of[k]->set(r, cell == "nan" || cell == "-nan"
                                 ? std::numeric_limits<double>::quiet_NaN()
                                 : std::stod(cell) * scale_of[k]);
      }
    } catch (const std::logic_error&) {
      fail(number, at + ": not a number");
    }
    const std::size_t first_text = want - texts;
    r.outcome = cells[first_text];
    r.success = cells[first_text + 1] == "1";
    r.cause = cells[first_text + 2];
    // Before issue 10 the landing's DCBF was the only barrier judged.
    if (r.cause == "barrier_violation") r.cause = "dcbf_violation";
    if (texts > kOlderTextColumns) r.error = cells[first_text + 3];
    runs.push_back(std::move(r));
  }
  return runs;
}

}  // namespace cbfnav::sim
