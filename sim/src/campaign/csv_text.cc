#include "csv_text.h"

#include <stdexcept>

namespace cbfnav::sim {

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    quoted += c;
    if (c == '"') quoted += '"';
  }
  return quoted + "\"";
}

bool ReadCsvRecord(std::istream& in, std::vector<std::string>* fields, int* lines) {
  fields->clear();
  std::string line;
  if (!std::getline(in, line)) return false;
  ++*lines;
  std::string field;
  bool quoted = false;
  for (std::size_t k = 0;; ++k) {
    if (k == line.size()) {
      if (!quoted) break;
      // A line break inside quotes belongs to the field.
      if (!std::getline(in, line)) throw std::invalid_argument("a quoted field is not closed");
      ++*lines;
      field += '\n';
      k = static_cast<std::size_t>(-1);
      continue;
    }
    const char c = line[k];
    if (quoted) {
      if (c != '"') {
        field += c;
      } else if (k + 1 < line.size() && line[k + 1] == '"') {
        field += '"';
        ++k;
      } else {
        quoted = false;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields->push_back(std::move(field));
      field.clear();
    } else {
      field += c;
    }
  }
  fields->push_back(std::move(field));
  return true;
}

}  // namespace cbfnav::sim
