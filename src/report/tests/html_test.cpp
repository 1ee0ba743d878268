// The HTML writer: the plots' numbers rounded to 6 significant digits (integers, zero and
// non-finite values as they are), duplicated ids refused, script text kept inside its element.
#include "report/html.h"

#include <gtest/gtest.h>

#include <limits>

namespace hevsim::report {
namespace {

std::string data_of(const std::string& html) {
  const auto a = html.find("id=\"hevsim-data\">");
  const auto b = html.find("</script>", a);
  return html.substr(a, b - a);
}

TEST(ReportHtml, PlotNumbersAreRoundedToSixSignificantDigits) {
  Report r{"t", "", {}, {}};
  r.sections.push_back(Section{"s", "", {}, {}});
  r.sections[0].figures.push_back(
      Figure{"f", "title", nlohmann::json::array({{{"x", {0.123456789, 123456.789, 1180.0100000000002, 0.0, 7, -2.5e-7}},
                                                     {"y", {std::numeric_limits<double>::quiet_NaN()}}}}),
             nlohmann::json::object()});
  const auto d = data_of(render_html(r, "/* Plotly */"));
  EXPECT_NE(d.find("[0.123457,123457.0,1180.01,0.0,7,-2.5e-07]"), std::string::npos) << d;
  EXPECT_NE(d.find("\"y\":[null]"), std::string::npos) << d;  // NaN: a gap in the plot
}

TEST(ReportHtml, DuplicatedFigureIdsAreRefused) {
  Report r{"t", "", {}, {}};
  r.sections.push_back(Section{"s", "", {}, {Figure{"a", "", {}, {}}, Figure{"a", "", {}, {}}}});
  EXPECT_THROW(render_html(r, ""), std::logic_error);
}

TEST(ReportHtml, ScriptTextCannotCloseItsElement) {
  Report r{"t", "", {}, {}};
  r.sections.push_back(Section{"s", "", {}, {Figure{"a", "</script><b>", {}, {}}}});
  const auto h = render_html(r, "");
  EXPECT_EQ(h.find("</script><b>"), std::string::npos);
}

}  // namespace
}  // namespace hevsim::report
