#include "shaderlamps/pipeline/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace shaderlamps {

std::string RenderSvgPlot(const std::vector<PlotPanel>& panels, int width, int panel_height) {
  const int left = 60, right = 150, top = 28, bottom = 36;
  const int height = static_cast<int>(panels.size()) * panel_height;
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
      "font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      width, height, width, height);
  for (size_t k = 0; k < panels.size(); ++k) {
    const PlotPanel& panel = panels[k];
    const double y0 = double(k) * panel_height;
    double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
    for (const PlotSeries& s : panel.series) {
      for (double x : s.x) {
        if (std::isfinite(x)) {
          x_min = std::min(x_min, x);
          x_max = std::max(x_max, x);
        }
      }
    }
    if (!(x_max > x_min)) {
      x_min = 0;
      x_max = 1;
    }
    const double plot_w = width - left - right, plot_h = panel_height - top - bottom;
    auto sx = [&](double x) { return left + (x - x_min) / (x_max - x_min) * plot_w; };
    auto sy = [&](double y) { return y0 + top + (1 - (y - panel.y_min) / (panel.y_max - panel.y_min)) * plot_h; };
    svg += fmt::format("<text x=\"{}\" y=\"{:.1f}\" font-size=\"13\" font-weight=\"bold\">{}</text>\n", left, y0 + 18, panel.title);
    svg += fmt::format("<rect x=\"{}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#444\"/>\n", left, y0 + top, plot_w, plot_h);
    for (int t = 0; t <= 4; ++t) {
      const double y = panel.y_min + (panel.y_max - panel.y_min) * t / 4.0;
      svg += fmt::format("<line x1=\"{}\" x2=\"{:.1f}\" y1=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>"
                         "<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:.2g}</text>\n",
                         left, left + plot_w, sy(y), sy(y), left - 4, sy(y) + 4, y);
      const double x = x_min + (x_max - x_min) * t / 4.0;
      svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{:.3g}</text>\n", sx(x), y0 + top + plot_h + 14, x);
    }
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n", left + plot_w / 2, y0 + panel_height - 6, panel.x_label);
    svg += fmt::format("<text x=\"14\" y=\"{:.1f}\" transform=\"rotate(-90 14 {:.1f})\" text-anchor=\"middle\">{}</text>\n",
                       y0 + top + plot_h / 2, y0 + top + plot_h / 2, panel.y_label);
    for (size_t s = 0; s < panel.series.size(); ++s) {
      const PlotSeries& series = panel.series[s];
      std::string path;
      bool pen_down = false;
      for (size_t i = 0; i < series.x.size() && i < series.y.size(); ++i) {
        if (!std::isfinite(series.x[i]) || !std::isfinite(series.y[i])) {
          pen_down = false;
          continue;
        }
        const double y = std::clamp(series.y[i], panel.y_min, panel.y_max);
        path += fmt::format("{}{:.1f},{:.1f} ", pen_down ? "L" : "M", sx(series.x[i]), sy(y));
        pen_down = true;
      }
      svg += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.6\"{}/>\n", path, series.color,
                         series.dashed ? " stroke-dasharray=\"4 3\"" : "");
      const double ly = y0 + top + 12 + 16 * double(s);
      svg += fmt::format("<line x1=\"{:.1f}\" x2=\"{:.1f}\" y1=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"2\"{}/>"
                         "<text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>\n",
                         left + plot_w + 10, left + plot_w + 30, ly, ly, series.color,
                         series.dashed ? " stroke-dasharray=\"4 3\"" : "", left + plot_w + 34, ly + 4, series.label);
    }
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace shaderlamps
