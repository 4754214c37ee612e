#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "cbfnav/sim/campaign/run_outcome.h"

namespace cbfnav::sim {

/// runs.csv: one row per run, inputs (degrees for angles, labelled) then outcomes. Numbers are
/// written with enough digits to read back exactly.
void WriteRunsCsv(const std::vector<RunOutcome>& runs, std::ostream& out);
/// Reads WriteRunsCsv's format, columns matched by the header's names (so older files without
/// the camera-error columns read too, with the SampledInputs defaults); throws
/// std::invalid_argument naming the source, the line and the column.
std::vector<RunOutcome> ReadRunsCsv(std::istream& in, const std::string& source);

}  // namespace cbfnav::sim
