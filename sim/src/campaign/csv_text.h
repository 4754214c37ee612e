#pragma once

// Text fields of runs.csv (RFC 4180): a field holding a comma, a double quote or a line break is
// quoted, its quotes doubled.

#include <istream>
#include <string>
#include <vector>

namespace cbfnav::sim {

/// `text` as one CSV field.
std::string CsvField(const std::string& text);

/// Reads the next record (a quoted field may span lines) into `fields`, adding the lines it took
/// to `*lines`. False at the end of the input; throws std::invalid_argument for a quote left open.
bool ReadCsvRecord(std::istream& in, std::vector<std::string>* fields, int* lines);

}  // namespace cbfnav::sim
