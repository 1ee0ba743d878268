// The HTML writer: the plots' numbers rounded to 6 significant digits (integers, zero and
// non-finite values as they are), duplicated ids refused, script text kept inside its element.
#include "report/html.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <limits>
#include <string>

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

std::string between(const std::string& html, const std::string& open, const std::string& close) {
  const auto a = html.find(open);
  if (a == std::string::npos) return "";
  return html.substr(a + open.size(), html.find(close, a) - a - open.size());
}

std::string unbase64(const std::string& s) {
  const std::string abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned v = 0;
  int bits = 0;
  for (char c : s) {
    const auto k = abc.find(c);
    if (k == std::string::npos) break;  // '=' padding
    v = (v << 6) | static_cast<unsigned>(k);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((v >> bits) & 0xFF);
    }
  }
  return out;
}

std::string gunzip(const std::string& in) {
  z_stream z{};
  EXPECT_EQ(inflateInit2(&z, 15 + 16), Z_OK);
  std::string out(1 << 20, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(inflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  inflateEnd(&z);
  return out;
}

TEST(ReportHtml, PlotlyTravelsGzippedAndUnpacksToItself) {
  std::string js = "/* Plotly */ var Plotly = {};";
  for (int i = 0; i < 2000; ++i) js += "x" + std::to_string(i) + (i % 7 == 0 ? "</script>" : ";");  // any bytes, any length
  for (const auto& text : {js, js + "a", js + "ab"}) {  // the three base64 paddings
    const auto h = render_html(Report{"t", "", {}, {}}, text);
    const auto packed = between(h, "id=\"hevsim-plotly\">", "</script>");
    ASSERT_FALSE(packed.empty());
    EXPECT_LT(packed.size(), text.size());
    EXPECT_EQ(gunzip(unbase64(packed)), text);
  }
}

TEST(ReportHtml, ContentsLinkEverySection) {
  Report r{"t", "", {}, {}};
  for (const char* title : {"first", "second", "third"}) r.sections.push_back(Section{title, "", {}, {}});
  const auto h = render_html(r, "");
  for (int k = 1; k <= 3; ++k) {
    EXPECT_NE(h.find("<section id=\"section-" + std::to_string(k) + "\">"), std::string::npos) << k;
    EXPECT_NE(h.find("<a href=\"#section-" + std::to_string(k) + "\">" + r.sections[static_cast<std::size_t>(k - 1)].title + "</a>"),
              std::string::npos)
        << k;
  }
  EXPECT_EQ(h.find("section-4"), std::string::npos);
}

}  // namespace
}  // namespace hevsim::report
