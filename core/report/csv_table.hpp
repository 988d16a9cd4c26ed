#pragma once
// The run directory's CSV files and summary.json, read back for the report.
#include <filesystem>
#include <string>
#include <vector>

namespace millfire {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  bool empty() const { return rows.empty(); }
  int index(const std::string& column) const;  // -1 if absent
  bool has(const std::string& column) const { return index(column) >= 0; }
  // Numbers of one column; empty cells and text read as NaN; an absent column is empty.
  std::vector<double> numbers(const std::string& column) const;
  std::vector<std::string> text(const std::string& column) const;
};

// An absent file reads as an empty table (no header).
CsvTable read_csv(const std::filesystem::path& path);
std::string read_text(const std::filesystem::path& path);  // "" if absent

// The number after "key": in a flat JSON object; NaN if absent.
double json_number(const std::string& json, const std::string& key);
// The string after "key": in a flat JSON object (no escapes); empty if absent.
std::string json_text(const std::string& json, const std::string& key);

}  // namespace millfire
