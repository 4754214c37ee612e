#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "cbfnav/sim/campaign/run_outcome.h"

namespace cbfnav::sim {

/// runs.csv: one row per run, inputs (angles in radians, labelled) then outcomes, then the text
/// columns outcome, success, cause and error (quoted when needed, RFC 4180). Numbers are written
/// with enough digits to read back exactly.
void WriteRunsCsv(const std::vector<RunOutcome>& runs, std::ostream& out);
/// The same in parts, for a row written as soon as its run lands: the header line, one row.
void WriteRunsCsvHeader(std::ostream& out);
void WriteRunsCsvRow(const RunOutcome& run, std::ostream& out);
/// Reads WriteRunsCsv's format, columns matched by the header's names (so older files without
/// the camera-error, geometry, altitude, marker or error columns read too, with the defaults, and
/// their cause barrier_violation reads as dcbf_violation); throws
/// std::invalid_argument naming the source, the line and the column.
std::vector<RunOutcome> ReadRunsCsv(std::istream& in, const std::string& source);

}  // namespace cbfnav::sim
