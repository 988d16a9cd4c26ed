#include "report/csv_table.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace millfire {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

double to_number(const std::string& s) {
  if (s.empty()) return NAN;
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  return end == s.c_str() ? NAN : x;
}

}  // namespace

int CsvTable::index(const std::string& column) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == column) return static_cast<int>(i);
  return -1;
}

std::vector<double> CsvTable::numbers(const std::string& column) const {
  std::vector<double> out;
  const int c = index(column);
  if (c < 0) return out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(c < static_cast<int>(r.size()) ? to_number(r[c]) : NAN);
  return out;
}

std::vector<std::string> CsvTable::text(const std::string& column) const {
  std::vector<std::string> out;
  const int c = index(column);
  if (c < 0) return out;
  for (const auto& r : rows) out.push_back(c < static_cast<int>(r.size()) ? r[c] : std::string());
  return out;
}

CsvTable read_csv(const std::filesystem::path& path) {
  CsvTable t;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return t;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  t.header = split(line);
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) t.rows.push_back(split(line));
  }
  return t;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double json_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\"");
  if (at == std::string::npos) return NAN;
  const auto colon = json.find(':', at);
  if (colon == std::string::npos) return NAN;
  return to_number(json.substr(json.find_first_not_of(" \t\n", colon + 1)));
}

std::string json_text(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\"");
  if (at == std::string::npos) return "";
  const auto open = json.find('"', json.find(':', at));
  if (open == std::string::npos) return "";
  return json.substr(open + 1, json.find('"', open + 1) - open - 1);
}

}  // namespace millfire
