// Minimal line plots as standalone SVG (no scripts, no fonts to load): one or more panels
// stacked vertically, each with axes, ticks, a title and coloured series with a legend.
#pragma once

#include <string>
#include <vector>

namespace shaderlamps {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;  // same length; NaN breaks the line
  std::string color = "#1f77b4";
  bool dashed = false;
};

struct PlotPanel {
  std::string title;
  std::string x_label, y_label;
  double y_min = 0, y_max = 1;
  std::vector<PlotSeries> series;
};

// Returns the SVG document text.
std::string RenderSvgPlot(const std::vector<PlotPanel>& panels, int width = 720, int panel_height = 180);

}  // namespace shaderlamps
