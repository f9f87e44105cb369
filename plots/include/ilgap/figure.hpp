#pragma once
// A figure as data: panels of series of points with optional error bars, drawn
// by one renderer in one visual style (plots/src/style.hpp). Builders in
// plots/src turn result files into Figures; render_figure turns a Figure into
// an image with gnuplot-iostream.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ilgap/plots.hpp"

namespace ilgap {

struct PlotPoint {
  double x = 0, y = 0;
  double lower = 0, upper = 0;  // the error bar; equal to y when there is none
};

struct Series {
  // points_with_ci: markers joined by a line, with error bars; markers_with_ci:
  // the same without the line (Monte Carlo); line: an exact curve; fit_line:
  // dashed; reference_line: a theory slope, dotted; open_points: a large open
  // circle around marked cells (e.g. saturated ones); dots: small filled
  // points without error bars (scatter plots, phase portraits); band: the
  // shaded region between lower and upper (a confidence band; pair it with a
  // line for the mean).
  enum class Style {
    points_with_ci,
    markers_with_ci,
    line,
    fit_line,
    reference_line,
    open_points,
    dots,
    band
  };
  std::string label;   // gnuplot enhanced text; empty: not in the key
  std::string colour;  // "#rrggbb"
  Style style = Style::points_with_ci;
  int point_type = 7;
  std::vector<PlotPoint> points;
};

struct Panel {
  std::string title;  // empty for a one-panel figure (the figure's title is used)
  std::string x_label, y_label;
  bool log_x = false, log_y = false;
  std::optional<double> y_min, y_max;  // e.g. a common range across panels; else from the data
  // In a multi-panel figure: this panel's own key inside it at this gnuplot
  // position (e.g. "top right"), for panels whose series differ; empty: the
  // figure's common key (Figure::key).
  std::string key_position;
  std::vector<Series> series;
};

struct Figure {
  std::string name;      // file stem, e.g. "rate-mm-lower-bound-S2-mm-gap-vs-n"
  std::string title;     // instance and parameters
  std::string subtitle;  // one smaller line under the title
  std::vector<Panel> panels;
  int rows = 1, columns = 1;
  bool key = true;         // one key below the panels (taken from the first panel)
  std::string caption;     // what the figure shows (written to FIG.txt with the provenance)
  std::string provenance;  // where the data came from: config name, seed, files
};

// Writes out/NAME.EXT with gnuplot (through a temporary name renamed into
// place) and out/NAME.txt. Throws InputError if gnuplot fails, with its message.
void render_figure(const Figure& figure, const std::filesystem::path& out, ImageFormat format,
                   const std::filesystem::path& gnuplot, const std::string& command);

}  // namespace ilgap
