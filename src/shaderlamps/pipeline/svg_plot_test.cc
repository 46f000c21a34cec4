#include "shaderlamps/pipeline/svg_plot.h"

#include <cmath>

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

TEST(RenderSvgPlot, DrawsEveryPanelAndSeriesAndBreaksAtNaN) {
  PlotPanel a{"first", "x", "y", 0, 1, {{"one", {0, 1, 2}, {0, 0.5, 1}}, {"two", {0, 1, 2}, {1, std::nan(""), 0}, "#f00", true}}};
  PlotPanel b{"second", "x", "y", 0, 1, {{"three", {0, 1}, {0.2, 0.4}}}};
  const std::string svg = RenderSvgPlot({a, b});
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(Count(svg, "<path"), 3u);
  EXPECT_NE(svg.find(">first<"), std::string::npos);
  EXPECT_NE(svg.find(">second<"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  // The NaN splits "two" into two pieces: two move-to commands in its path.
  const size_t two = svg.find("stroke=\"#f00\"");
  const size_t path_start = svg.rfind("<path d=\"", two);
  EXPECT_EQ(Count(svg.substr(path_start, two - path_start), "M"), 2u);
}

}  // namespace
}  // namespace shaderlamps
