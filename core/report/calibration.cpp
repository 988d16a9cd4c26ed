#include "report/calibration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace millfire {
namespace {

struct Target {
  const char* id;
  const char* moved_by;  // what the model says moves it
  const char* target;
  const char* paper;
  const char* unit;
  double low, high;
  double SeedFigures::*value;
};

const Target targets[] = {
    {"steady_flow",
     "the settled initial state and the motion (motion.*); the criterion compares 3-cycle averages with the last 3 "
     "cycles, so a run must outlast the flow's settling by 6 cycles",
     "time to steady periodic flow", "about 1 s", "s", 0.5, 1.5, &SeedFigures::time_to_steady_flow},
    {"restitution",
     "contact.ball_vial.restitution and contact_duration_us, contact.clamp_attraction (a clamped "
     "dashpot dissipates less than the input e says)",
     "mean ball restitution at the vial", "about 0.5", "", 0.45, 0.55, &SeedFigures::restitution},
    {"impact_speed",
     "the assumed SPEX trajectory: motion.stroke_amplitude_mm, motion.arm_length_mm, "
     "motion.vertical_amplitude_mm",
     "mean ball impact speed", "about 4.9 m/s", "m/s", 4.2, 5.6, &SeedFigures::impact_speed},
    {"time_to_95", "reaction.time_unit_s, reaction.ignition_distance_mm, reaction.maximum_temperature_K",
     "time from first ignition to 95 % ignited", "0.083 s", "s", 0.04, 0.17, &SeedFigures::time_to_95},
    {"cycles_to_95", "as the time to 95 %, with motion.frequency_hz", "cycles for the reaction to propagate", "1-2",
     "cycles", 1, 3, &SeedFigures::cycles_to_95},
    {"ignition_peaks", "few peaks per run make it noisy: more seeds (--seeds-dir); reaction.time_unit_s",
     "ignition peaks after vial reversals (fraction of peaks within 1/4 cycle after one)", "yes", "", 0.75, 1.0,
     &SeedFigures::ignition_peak_fraction},
};

std::string generic_note(const CalibrationRow& r, const Target& t) {
  const std::string what = r.seeds == 0 ? "no value: the run did not reach this measurement (run to the paper's 1.2 s "
                                          "or longer)"
                                        : "outside the band with the configuration as run";
  return what + "; nothing was tried for it yet (no entry in the notes file). What moves it: " + t.moved_by + ".";
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

}  // namespace

std::vector<CalibrationRow> calibration_table(const std::vector<SeedFigures>& seeds,
                                              const std::map<std::string, std::string>& notes) {
  std::vector<CalibrationRow> rows;
  for (const auto& t : targets) {
    CalibrationRow r;
    r.id = t.id;
    r.target = t.target;
    r.paper = t.paper;
    r.unit = t.unit;
    r.band_low = t.low;
    r.band_high = t.high;
    r.seeds_total = static_cast<int>(seeds.size());
    std::vector<double> v;
    for (const auto& s : seeds)
      if (std::isfinite(s.*t.value)) v.push_back(s.*t.value);
    r.seeds = static_cast<int>(v.size());
    r.mean = r.sd = r.min = r.max = NAN;
    if (!v.empty()) {
      r.min = *std::min_element(v.begin(), v.end());
      r.max = *std::max_element(v.begin(), v.end());
      r.mean = 0;
      for (double x : v) r.mean += x / v.size();
      if (v.size() > 1) {
        double squares = 0;
        for (double x : v) squares += (x - r.mean) * (x - r.mean);
        r.sd = std::sqrt(squares / (v.size() - 1));
      }
    }
    r.pass = r.seeds > 0 && r.mean >= r.band_low && r.mean <= r.band_high;
    if (!r.pass) {
      const auto n = notes.find(r.id);
      r.note = n != notes.end() ? n->second : generic_note(r, t);
    }
    rows.push_back(r);
  }
  return rows;
}

std::map<std::string, std::string> parse_notes(const std::string& text) {
  std::map<std::string, std::string> notes;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    auto trim = [](std::string x) {
      x.erase(0, x.find_first_not_of(" \t"));
      x.erase(x.find_last_not_of(" \t\r") + 1);
      return x;
    };
    notes[trim(line.substr(0, colon))] = trim(line.substr(colon + 1));
  }
  return notes;
}

std::string value_cell(const CalibrationRow& r) {
  if (r.seeds == 0) return fmt::format("not reached (0 of {} seeds)", r.seeds_total);
  const std::string unit = r.unit.empty() || r.unit == "cycles" ? "" : " " + r.unit;
  // Three digits, or as many more as it takes for the mean shown to lie on its verdict's
  // side of the band's edge (a mean of 0.4499 is a miss of 0.45-0.55, not "0.45").
  int digits = 3;
  auto shown_in_band = [&](int d) {
    const double shown = std::stod(fmt::format("{:.{}g}", r.mean, d));
    return shown >= r.band_low && shown <= r.band_high;
  };
  while (digits < 9 && shown_in_band(digits) != r.pass) ++digits;
  std::string s = fmt::format("{:.{}g}{}", r.mean, digits, unit);
  if (r.seeds > 1) s += fmt::format(" ± {:.2g} [{:.3g}, {:.3g}]", r.sd, r.min, r.max);
  s += fmt::format(" ({} of {} seeds)", r.seeds, r.seeds_total);
  return s;
}

static std::string band_cell(const CalibrationRow& r) {
  const std::string unit = r.unit.empty() || r.unit == "cycles" ? "" : " " + r.unit;
  return r.id == "ignition_peaks" ? fmt::format(">= {:g} of peaks", r.band_low)
                                  : fmt::format("{:g}-{:g}{}", r.band_low, r.band_high, unit);
}

std::string calibration_markdown(const std::vector<CalibrationRow>& rows) {
  std::string out = "| target | paper | band | millfire: mean [range] | result |\n|---|---|---|---|---|\n";
  for (const auto& r : rows)
    out += fmt::format("| {} | {} | {} | {} | {} |\n", r.target, r.paper, band_cell(r), value_cell(r),
                       r.pass ? "pass" : "**miss**");
  int any = 0;
  for (const auto& r : rows)
    if (!r.pass)
      out +=
          fmt::format("{}- **{}** (miss): {}\n", any++ ? "" : "\nWhat was tried for the misses:\n\n", r.target, r.note);
  return out;
}

std::string calibration_html(const std::vector<CalibrationRow>& rows) {
  std::string out =
      "<table>\n<tr><th>target</th><th>paper</th><th>band</th><th>millfire: mean [range]</th>"
      "<th>result</th></tr>\n";
  for (const auto& r : rows)
    out += fmt::format("<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                       r.pass ? "" : " class=\"miss\"", html_escape(r.target), html_escape(r.paper),
                       html_escape(band_cell(r)), html_escape(value_cell(r)), r.pass ? "pass" : "<b>miss</b>");
  out += "</table>\n";
  int any = 0;
  for (const auto& r : rows)
    if (!r.pass)
      out +=
          fmt::format("{}<li><b>{}</b> (miss): {}</li>\n", any++ ? "" : "<p>What was tried for the misses:</p><ul>\n",
                      html_escape(r.target), html_escape(r.note));
  if (any) out += "</ul>\n";
  return out;
}

std::string calibration_text(const std::vector<CalibrationRow>& rows) {
  std::string out = fmt::format("{:<44} {:<14} {:<18} {:<38} {}\n", "target", "paper", "band", "millfire", "result");
  for (const auto& r : rows) {
    std::string target = r.target.substr(0, r.target.find(" ("));
    out += fmt::format("{:<44} {:<14} {:<18} {:<38} {}\n", target, r.paper, band_cell(r), value_cell(r),
                       r.pass ? "pass" : "MISS");
  }
  return out;
}

}  // namespace millfire
