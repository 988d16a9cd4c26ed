#include "report/page.hpp"

#include <fmt/format.h>

#include "io/atomic_file.hpp"
#include "report/csv_table.hpp"

namespace millfire {
namespace fs = std::filesystem;
namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

std::string data_uri(const fs::path& png) { return "data:image/png;base64," + base64(read_text(png)); }

const char* style = R"(<style>
body { font-family: sans-serif; max-width: 1060px; margin: 2em auto; color: #202020; }
table { border-collapse: collapse; margin: 1em 0; }
td, th { border: 1px solid #bbb; padding: 4px 8px; text-align: left; vertical-align: top; }
tr.miss td { color: #c00000; }
.note { color: #806000; }
figure { margin: 1.5em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
.frames img { width: 32%; margin-right: 1%; }
</style>
)";

}  // namespace

std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    unsigned v = 0;
    for (size_t k = 0; k < 3; ++k) v = v << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (size_t k = 0; k < 4; ++k) out += k <= n ? digits[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

void write_report_page(const fs::path& run_dir, const ReportPage& p) {
  std::string md = fmt::format("# {}\n\n", p.title), html;
  html = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + escape(p.title) + "</title>\n" + style +
         "</head><body>\n<h1>" + escape(p.title) + "</h1>\n<table>\n";
  for (const auto& [k, v] : p.facts) {
    md += fmt::format("- {}: {}\n", k, v);
    html += fmt::format("<tr><th>{}</th><td>{}</td></tr>\n", escape(k), escape(v));
  }
  html += "</table>\n";
  md += "\nMeasurement definitions: docs/report.md in the millfire sources.\n";
  if (!p.problems.empty()) {
    md += "\n**Missing inputs:**\n\n";
    html += "<p class=\"note\">Missing inputs:</p><ul class=\"note\">\n";
    for (const auto& s : p.problems) md += "- " + s + "\n", html += "<li>" + escape(s) + "</li>\n";
    html += "</ul>\n";
  }
  md += "\n## Calibration and validation (docs/model.md section 9)\n\n" + calibration_markdown(p.calibration);
  html += "<h2>Calibration and validation (docs/model.md section 9)</h2>\n" + calibration_html(p.calibration);
  if (!p.comparisons.empty()) {
    md += "\n## Beside the experiment (not graded)\n\n| quantity | millfire |\n|---|---|\n";
    html += "<h2>Beside the experiment (not graded)</h2>\n<table>\n<tr><th>quantity</th><th>millfire</th></tr>\n";
    for (const auto& [k, v] : p.comparisons) {
      md += fmt::format("| {} | {} |\n", k, v);
      html += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", escape(k), escape(v));
    }
    html += "</table>\n";
  }
  for (const PageTable& t : p.tables) {
    md += fmt::format("\n## {}\n\n{}\n\n|", t.title, t.note);
    html += fmt::format("<h2>{}</h2>\n<p>{}</p>\n<table>\n<tr>", escape(t.title), escape(t.note));
    for (const auto& h : t.header) md += " " + h + " |", html += "<th>" + escape(h) + "</th>";
    md += "\n|";
    for (size_t k = 0; k < t.header.size(); ++k) md += "---|";
    md += "\n";
    html += "</tr>\n";
    for (const auto& r : t.rows) {
      md += "|";
      html += "<tr>";
      for (const auto& cell : r) md += " " + cell + " |", html += "<td>" + escape(cell) + "</td>";
      md += "\n";
      html += "</tr>\n";
    }
    html += "</table>\n";
  }
  md += "\n## Figures\n";
  html += "<h2>Figures</h2>\n";
  for (const auto& f : p.figures) {
    md += fmt::format("\n### {}\n\n", f.title);
    html += fmt::format("<figure><figcaption><b>{}</b>. {}</figcaption>\n", escape(f.title), escape(f.caption));
    if (f.made) {
      md += fmt::format("![{}]({})\n\n{}\n", f.title, f.file, f.caption);
      html += fmt::format("<img alt=\"{}\" src=\"{}\">\n", escape(f.title), data_uri(run_dir / f.file));
    } else {
      md += fmt::format("*Not drawn: {}.*\n\n{}\n", f.note, f.caption);
      html += fmt::format("<p class=\"note\">Not drawn: {}.</p>\n", escape(f.note));
    }
    html += "</figure>\n";
  }
  md += "\n## Camera frames (cf. paper Figs. 2 and 5)\n\n" + p.frames_note + "\n";
  html += "<h2>Camera frames (cf. paper Figs. 2 and 5)</h2>\n<p>" + escape(p.frames_note) + "</p>\n";
  std::string camera;
  for (const auto& s : p.frames) {
    if (s.camera != camera) {
      if (!camera.empty()) html += "</div>\n";
      camera = s.camera;
      md += fmt::format("\n**{}**\n\n", camera);
      html += fmt::format("<h3>{}</h3>\n<div class=\"frames\">\n", escape(camera));
    }
    const std::string label = fmt::format("{} (t = {:.4f} s)", s.moment, s.time);
    md += fmt::format("![{}]({}) {}\n", label, s.file, label);
    html += fmt::format("<img alt=\"{0}\" title=\"{0}\" src=\"{1}\">\n", escape(label), data_uri(run_dir / s.file));
  }
  if (!camera.empty()) html += "</div>\n";
  html += "</body></html>\n";
  write_file_atomically(run_dir / "report.md", md);
  write_file_atomically(run_dir / "report.html", html);
}

}  // namespace millfire
