#include "report/html.h"

#include <fmt/format.h>
#include <zlib.h>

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

// Screen: one column of at most 1200 px. Print (A4, Chromium's "print to PDF"): the contents
// on the first page, each section on a new page, plots and table rows not split across
// pages, the plots redrawn at the page's width (boot script) at their screen height, no plot
// toolbar.
const char* const style = R"(
body{font-family:system-ui,sans-serif;margin:1.5em auto;max-width:1200px;color:#222}
h1{margin-bottom:.2em} .sub{color:#666;margin-top:0}
table{border-collapse:collapse;margin:.5em 0 1.2em 0;font-size:.9em}
th,td{border:1px solid #ccc;padding:.25em .6em;text-align:right} th{background:#f2f2f2}
td:first-child,th:first-child{text-align:left}
.plot{width:100%;height:420px;margin-bottom:1em}
section{border-top:2px solid #ddd;margin-top:1.5em}
.files a{margin-right:1em}
nav.toc ol{columns:2;margin:.3em 0 1em 0} nav.toc li{break-inside:avoid}
#hevsim-status{color:#a00}
@page{size:A4;margin:12mm}
@media print{
body{max-width:none;margin:0;font-size:9pt}
nav.toc{break-after:page}
section{break-before:page;border-top:none;margin-top:0}
h2,h3{break-after:avoid}
tr,.plot{break-inside:avoid}
table{font-size:8pt}
.modebar-container{display:none!important}
a{color:inherit;text-decoration:none}
}
)";

// Unpacks Plotly.js (gzip, base64: a third of its 4.8 MB), draws every figure from the
// embedded data and marks the body when done (the browser test waits for it). For printing,
// the plots are redrawn at the width of the printed page and back after it.
const char* const boot = R"(
(async function(){
  var status = document.getElementById('hevsim-status');
  try {
    var bin = atob(document.getElementById('hevsim-plotly').textContent);
    var bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    var js = await new Response(new Blob([bytes]).stream().pipeThrough(new DecompressionStream('gzip'))).text();
    var s = document.createElement('script');
    s.textContent = js;
    document.head.appendChild(s);
  } catch (e) {
    status.textContent = 'The plots need a browser that can unpack gzip (DecompressionStream: Chromium 80, Firefox 113, Safari 16.4 or later): ' + e;
    throw e;
  }
  var doc = JSON.parse(document.getElementById('hevsim-data').textContent);
  window.HEVSIM_PLOTS = doc.figures.map(function(f){ return f.id; });
  var pending = doc.figures.map(function(f){
    var layout = Object.assign({title:{text:f.title, font:{size:14}}, margin:{t:40,l:60,r:20,b:50}}, f.layout);
    return Plotly.newPlot(f.id, f.data, layout, {responsive:true, displaylogo:false});
  });
  function resize(){ doc.figures.forEach(function(f){ Plotly.Plots.resize(f.id); }); }
  window.addEventListener('beforeprint', resize);
  window.addEventListener('afterprint', resize);
  window.matchMedia('print').addEventListener('change', resize);
  Promise.all(pending).then(function(){ document.body.setAttribute('data-rendered', String(pending.length)); });
})();
)";

// gzip (RFC 1952, what DecompressionStream('gzip') reads) and base64 of a text.
std::string gzip(const std::string& in) {
  z_stream z{};
  if (deflateInit2(&z, Z_BEST_COMPRESSION, Z_DEFLATED, 15 + 16, 9, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("report: zlib deflateInit2 failed");
  std::string out(deflateBound(&z, static_cast<uLong>(in.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("report: zlib deflate failed");
  return out;
}

std::string base64(const std::string& in) {
  static const char* const abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const auto b = [&](std::size_t k) { return k < in.size() ? static_cast<unsigned char>(in[k]) : 0u; };
    const unsigned v = (b(i) << 16) | (b(i + 1) << 8) | b(i + 2);
    out += abc[(v >> 18) & 63];
    out += abc[(v >> 12) & 63];
    out += i + 1 < in.size() ? abc[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? abc[v & 63] : '=';
  }
  return out;
}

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
  h += "</head><body>\n";
  h += "<h1>" + escape(report.title) + "</h1>\n<p class=\"sub\">" + escape(report.subtitle) + "</p>\n";
  h += "<p id=\"hevsim-status\"></p>\n";
  if (!report.files.empty()) {
    h += "<p class=\"files\">Exports: ";
    for (const auto& f : report.files) h += "<a href=\"" + escape(f) + "\">" + escape(f) + "</a> ";
    h += "</p>\n";
  }
  h += "<nav class=\"toc\"><h2>Contents</h2><ol>\n";
  for (std::size_t k = 0; k < report.sections.size(); ++k)
    h += fmt::format("<li><a href=\"#section-{}\">{}</a></li>\n", k + 1, escape(report.sections[k].title));
  h += "</ol></nav>\n";
  for (std::size_t k = 0; k < report.sections.size(); ++k) {
    const auto& s = report.sections[k];
    h += fmt::format("<section id=\"section-{}\"><h2>", k + 1) + escape(s.title) + "</h2>\n";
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
  h += "<script type=\"application/gzip;base64\" id=\"hevsim-plotly\">" + base64(gzip(plotly_js)) + "</script>\n";
  h += "<script>" + std::string(boot) + "</script>\n</body></html>\n";
  return h;
}

void write_report(const std::filesystem::path& file, const Report& report) {
  const auto js = load_plotly_js();  // before any work is written
  io::write_file_atomic(file, render_html(report, js));
}

}  // namespace hevsim::report
