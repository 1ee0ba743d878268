#include "report/html.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "io/csv.h"
#include "io/error.h"

#ifndef HEVSIM_PLOTLY_JS
#define HEVSIM_PLOTLY_JS ""
#endif

namespace hevsim::report {
namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Text inside <script> must not contain "</script" (it would end the element early); "<\/" means
// the same inside JSON and JavaScript strings, where such text can only occur.
std::string script_safe(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' && i + 2 < s.size() && s[i + 1] == '/' && (s[i + 2] == 's' || s[i + 2] == 'S')) out += "<\\";
    else out += s[i];
  }
  return out;
}

const char* const style = R"(
body{font-family:system-ui,sans-serif;margin:1.5em auto;max-width:1200px;color:#222}
h1{margin-bottom:.2em} .sub{color:#666;margin-top:0}
table{border-collapse:collapse;margin:.5em 0 1.2em 0;font-size:.9em}
th,td{border:1px solid #ccc;padding:.25em .6em;text-align:right} th{background:#f2f2f2}
td:first-child,th:first-child{text-align:left}
.plot{width:100%;height:420px;margin-bottom:1em}
section{border-top:2px solid #ddd;margin-top:1.5em}
.files a{margin-right:1em}
)";

// Draws every figure from the embedded data; marks the body when done (the browser test waits for it).
const char* const boot = R"(
(function(){
  var doc = JSON.parse(document.getElementById('hevsim-data').textContent);
  window.HEVSIM_PLOTS = doc.figures.map(function(f){ return f.id; });
  var pending = doc.figures.map(function(f){
    var layout = Object.assign({title:{text:f.title}, margin:{t:40,l:60,r:20,b:50}}, f.layout);
    return Plotly.newPlot(f.id, f.data, layout, {responsive:true, displaylogo:false});
  });
  Promise.all(pending).then(function(){ document.body.setAttribute('data-rendered', String(pending.length)); });
})();
)";

// The plots' numbers to 6 significant digits (a plot needs no more; the exports beside the
// report keep full precision): halves the file of a long run. Integers stay as they are.
void round_numbers(nlohmann::json& j) {
  if (j.is_number_float()) {
    const double x = j.get<double>();
    if (std::isfinite(x) && std::abs(x) > 1e-200 && std::abs(x) < 1e200) {
      const double scale = std::pow(10.0, 5 - static_cast<int>(std::floor(std::log10(std::abs(x)))));
      j = std::round(x * scale) / scale;
    }
  } else if (j.is_array() || j.is_object()) {
    for (auto& v : j) round_numbers(v);
  }
}

}  // namespace

std::vector<std::string> Report::figure_ids() const {
  std::vector<std::string> ids;
  for (const auto& s : sections)
    for (const auto& f : s.figures) ids.push_back(f.id);
  return ids;
}

std::filesystem::path plotly_js_path() {
  if (const char* env = std::getenv("HEVSIM_PLOTLY_JS"); env && *env) return env;
  return HEVSIM_PLOTLY_JS;
}

std::string load_plotly_js() {
  const auto path = plotly_js_path();
  std::ifstream in(path, std::ios::binary);
  if (path.empty() || !in)
    throw io::DataError(fmt::format(
        "report: Plotly.js not found at '{}': run scripts/setup.sh (it installs the npm package plotly.js-dist-min "
        "into build/npm) or set HEVSIM_PLOTLY_JS to a plotly.min.js",
        path.string()));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (ss.str().find("Plotly") == std::string::npos)
    throw io::DataError(fmt::format("report: '{}' does not look like Plotly.js", path.string()));
  return ss.str();
}

std::string render_html(const Report& report, const std::string& plotly_js) {
  std::set<std::string> ids;
  nlohmann::json figs = nlohmann::json::array();
  for (const auto& s : report.sections)
    for (const auto& f : s.figures) {
      if (!ids.insert(f.id).second) throw std::logic_error("report: duplicated figure id " + f.id);
      figs.push_back({{"id", f.id}, {"title", f.title}, {"data", f.data}, {"layout", f.layout}});
      round_numbers(figs.back()["data"]);
    }

  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  h += "<title>" + escape(report.title) + "</title>\n<style>" + style + "</style>\n";
  h += "<script>" + script_safe(plotly_js) + "</script>\n</head><body>\n";
  h += "<h1>" + escape(report.title) + "</h1>\n<p class=\"sub\">" + escape(report.subtitle) + "</p>\n";
  if (!report.files.empty()) {
    h += "<p class=\"files\">Exports: ";
    for (const auto& f : report.files) h += "<a href=\"" + escape(f) + "\">" + escape(f) + "</a>";
    h += "</p>\n";
  }
  for (const auto& s : report.sections) {
    h += "<section><h2>" + escape(s.title) + "</h2>\n";
    if (!s.note.empty()) h += "<p>" + escape(s.note) + "</p>\n";
    for (const auto& t : s.tables) {
      if (!t.title.empty()) h += "<h3>" + escape(t.title) + "</h3>\n";
      h += "<table><tr>";
      for (const auto& c : t.header) h += "<th>" + escape(c) + "</th>";
      h += "</tr>\n";
      for (const auto& r : t.rows) {
        h += "<tr>";
        for (const auto& c : r) h += "<td>" + escape(c) + "</td>";
        h += "</tr>\n";
      }
      h += "</table>\n";
    }
    for (const auto& f : s.figures) h += "<div class=\"plot\" id=\"" + escape(f.id) + "\"></div>\n";
    h += "</section>\n";
  }
  // NaN and infinity become null in the JSON: Plotly leaves a gap there.
  h += "<script type=\"application/json\" id=\"hevsim-data\">" + script_safe(nlohmann::json{{"figures", figs}}.dump()) +
       "</script>\n";
  h += "<script>" + std::string(boot) + "</script>\n</body></html>\n";
  return h;
}

void write_report(const std::filesystem::path& file, const Report& report) {
  const auto js = load_plotly_js();  // before any work is written
  io::write_file_atomic(file, render_html(report, js));
}

}  // namespace hevsim::report
