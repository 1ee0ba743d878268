#pragma once
// A report as one self-contained HTML file: tables of key figures first, then interactive
// Plotly figures whose data travel inside the file (an embedded JSON document), and Plotly.js
// itself inlined, so that it opens from disk with no network.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hevsim::report {

struct Table {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

// A Plotly figure: traces and layout as Plotly takes them.
struct Figure {
  std::string id;  // unique in the report (the browser test finds plots by it)
  std::string title;
  nlohmann::json data = nlohmann::json::array();
  nlohmann::json layout = nlohmann::json::object();
};

struct Section {
  std::string title;
  std::string note;  // plain text under the title
  std::vector<Table> tables;
  std::vector<Figure> figures;
};

struct Report {
  std::string title, subtitle;
  std::vector<std::string> files;  // exports beside the report, linked at the top
  std::vector<Section> sections;
  std::vector<std::string> figure_ids() const;
};

// Plotly.js: $HEVSIM_PLOTLY_JS, else the file found at build time (scripts/setup.sh installs it).
std::filesystem::path plotly_js_path();
// Its text; a clear DataError when it is missing.
std::string load_plotly_js();

std::string render_html(const Report& report, const std::string& plotly_js);
// Renders with Plotly.js and writes atomically.
void write_report(const std::filesystem::path& file, const Report& report);

}  // namespace hevsim::report
