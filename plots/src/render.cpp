// One renderer for every figure: a Figure becomes one gnuplot script whose data
// go through gnuplot-iostream's send1d, drawn into a private scratch directory
// and written to its place through write_file_atomically only when gnuplot
// exits cleanly.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include <fmt/format.h>
#include <unistd.h>

#include "gnuplot_iostream.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/figure.hpp"
#include "ilgap/io.hpp"
#include "style.hpp"

namespace ilgap {
namespace fs = std::filesystem;
namespace {

std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string gnuplot_path_string(const fs::path& path) {
  std::string out = "'";
  for (const char c : path.string()) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// A tick label: 25, 0.5, 0.003, 2e-05.
std::string tick_label(double v) { return fmt::format("{:g}", v); }

// Ticks for a log axis over [lo, hi]: powers of ten, with 2 and 5 (or more)
// in between when the range spans few decades, so that every axis has labels.
std::vector<double> log_ticks(double lo, double hi) {
  const double decades = std::log10(hi / lo);
  std::vector<double> mantissas = {1};
  if (decades < 1.2)
    mantissas = {1, 1.5, 2, 3, 5, 7};
  else if (decades < 3.5)
    mantissas = {1, 2, 5};
  else if (decades < 6)
    mantissas = {1, 3};
  // At most about eight labelled decades.
  const int step = std::max(1, static_cast<int>(std::ceil(decades / 8.0)));
  std::vector<double> ticks;
  for (int k = static_cast<int>(std::floor(std::log10(lo))) - 1;
       k <= static_cast<int>(std::ceil(std::log10(hi))); ++k)
    for (const double m : mantissas) {
      if (k % step != 0) continue;
      const double v = m * std::pow(10.0, k);
      if (v >= lo && v <= hi) ticks.push_back(v);
    }
  return ticks;
}

// A tick label of a linear axis with long numbers (environment steps): 50k, 1.5M.
std::string thousands_label(double v) {
  if (std::abs(v) >= 1e6) return fmt::format("{:g}M", v / 1e6);
  if (std::abs(v) >= 1e3) return fmt::format("{:g}k", v / 1e3);
  return tick_label(v);
}

// Ticks for a linear axis over [lo, hi]: at most about five, at a step of
// 1, 2 or 5 × 10^k, so that long labels do not run into each other.
std::vector<double> linear_ticks(double lo, double hi) {
  const double least = (hi - lo) / 5;
  const double power = std::pow(10.0, std::floor(std::log10(least)));
  double step = 10 * power;
  for (const double m : {1.0, 2.0, 5.0})
    if (m * power >= least) {
      step = m * power;
      break;
    }
  std::vector<double> ticks;
  for (auto k = static_cast<long long>(std::ceil(lo / step)); static_cast<double>(k) * step <= hi;
       ++k)
    ticks.push_back(static_cast<double>(k) * step);
  return ticks;
}

std::string tics_command(const char* axis, const std::vector<double>& ticks,
                         std::string (*label)(double) = tick_label) {
  std::string out = fmt::format("set {}tics (", axis);
  for (std::size_t i = 0; i < ticks.size(); ++i)
    out += fmt::format("{}\"{}\" {:.17g}", i ? ", " : "", label(ticks[i]), ticks[i]);
  return out + ")\n";
}

struct Range {
  double lo = 0, hi = 0;
};

Range padded(double lo, double hi, bool log, double factor) {
  if (log) {
    if (hi <= lo) return {lo / 2, hi * 2};
    const double span = std::log10(hi / lo);
    const double pad = std::pow(10.0, std::max(span * factor, 0.04));
    return {lo / pad, hi * pad};
  }
  if (hi <= lo) return {lo - 1, hi + 1};
  const double pad = (hi - lo) * factor;
  return {lo - pad, hi + pad};
}

std::string panel_script(const Panel& panel, bool first_panel, bool multi, const Figure& figure) {
  std::string s =
      "unset logscale\nunset label\nunset title\nset xtics autofreq\nset ytics autofreq\n";
  std::vector<double> xs, ys;
  std::set<double> x_values;
  for (const auto& series : panel.series)
    for (const auto& p : series.points) {
      xs.push_back(p.x);
      x_values.insert(p.x);
      if (series.style == Series::Style::reference_line ||
          series.style == Series::Style::fit_line) {
        ys.push_back(p.y);
        continue;
      }
      for (const double v : {p.y, p.lower, p.upper})
        if (!panel.log_y || v > 0) ys.push_back(v);
    }
  const auto [xmin, xmax] = std::minmax_element(xs.begin(), xs.end());
  const auto [ymin, ymax] = std::minmax_element(ys.begin(), ys.end());
  const Range xr = padded(*xmin, *xmax, panel.log_x, 0.05);
  Range yr = padded(*ymin, *ymax, panel.log_y, 0.06);
  if (panel.y_min) yr.lo = *panel.y_min;
  if (panel.y_max) yr.hi = *panel.y_max;
  if (panel.log_x) {
    s += "set logscale x 10\n";
    if (x_values.size() <= 8)
      s += tics_command("x", {x_values.begin(), x_values.end()});
    else
      s += tics_command("x", log_ticks(xr.lo, xr.hi));
  } else if (std::max(std::abs(xr.lo), std::abs(xr.hi)) >= 1e4) {
    s += tics_command("x", linear_ticks(xr.lo, xr.hi), thousands_label);
  }
  if (panel.log_y) {
    s += "set logscale y 10\n";
    s += tics_command("y", log_ticks(yr.lo, yr.hi));
  } else {
    s += "set format y '%g'\n";
  }
  s += fmt::format("set xrange [{:.17g}:{:.17g}]\nset yrange [{:.17g}:{:.17g}]\n", xr.lo, xr.hi,
                   yr.lo, yr.hi);
  s += fmt::format("set xlabel {}\nset ylabel {}\n", style::quote(panel.x_label),
                   style::quote(panel.y_label));
  if (multi) {
    if (!panel.title.empty())
      s += fmt::format("set title {} font ',11'\n", style::quote(panel.title));
    if (!panel.key_position.empty())
      s += fmt::format(
          "set key inside {} vertical Left reverse font ',8' samplen 1.5 spacing 0.9 "
          "box lc rgb '#bbbbbb' opaque\n",
          panel.key_position);
    else if (first_panel && figure.key)
      s += "set key at screen 0.5, screen 0.01 center bottom horizontal Left reverse maxrows 1 "
           "samplen 2.5 width 2\n";
    else
      s += "unset key\n";
  } else {
    std::string title = figure.title;
    if (!figure.subtitle.empty()) title += "\n{/*0.82 " + figure.subtitle + "}";
    s += fmt::format("set title {} font ',12'\n", style::quote(title));
    if (figure.key)
      s += "set key below center horizontal Left reverse samplen 2.5 width 1\n";
    else
      s += "unset key\n";
  }
  return s;
}

std::string series_clause(const Series& series) {
  const std::string title =
      series.label.empty() ? std::string("notitle") : "title " + style::quote(series.label);
  const std::string colour = fmt::format("lc rgb '{}'", series.colour);
  switch (series.style) {
    case Series::Style::points_with_ci:
      return fmt::format("'-' using 1:2:3:4 with yerrorlines {} pt {} ps 1.1 lw 1.6 {}", colour,
                         series.point_type, title);
    case Series::Style::markers_with_ci:
      return fmt::format("'-' using 1:2:3:4 with yerrorbars {} pt {} ps 1.2 lw 1.4 {}", colour,
                         series.point_type, title);
    case Series::Style::line:
      return fmt::format("'-' using 1:2 with lines {} lw 2 {}", colour, title);
    case Series::Style::fit_line:
      return fmt::format("'-' using 1:2 with lines {} dt (8,5) lw 1.4 {}", colour, title);
    case Series::Style::reference_line:
      return fmt::format("'-' using 1:2 with lines {} dt (2,4) lw 2.2 {}", colour, title);
    case Series::Style::open_points:
      return fmt::format("'-' using 1:2 with points {} pt 6 ps 2.4 lw 1.2 {}", colour, title);
    case Series::Style::dots:
      return fmt::format("'-' using 1:2 with points {} pt {} ps 0.35 {}", colour, series.point_type,
                         title);
    case Series::Style::band:
      return fmt::format(
          "'-' using 1:3:4 with filledcurves fc rgb '{}' fs transparent solid 0.2 "
          "noborder {}",
          series.colour, title);
  }
  return "";
}

// SIGPIPE ignored while talking to gnuplot: if it dies on an error, writes
// fail instead of killing ilgap, and its exit status says what happened.
class IgnoreSigpipe {
 public:
  IgnoreSigpipe() {
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGPIPE, &ignore, &previous_);
  }
  ~IgnoreSigpipe() { sigaction(SIGPIPE, &previous_, nullptr); }
  IgnoreSigpipe(const IgnoreSigpipe&) = delete;
  IgnoreSigpipe& operator=(const IgnoreSigpipe&) = delete;

 private:
  struct sigaction previous_ {};
};

// A directory of its own under the system's temporary directory for gnuplot's
// image, log and exit status, removed with everything in it when done.
class ScratchDirectory {
 public:
  ScratchDirectory() {
    std::string name = (fs::temp_directory_path() / "ilgap-plot-XXXXXX").string();
    if (::mkdtemp(name.data()) == nullptr)
      throw IoError(fmt::format("{}: cannot create a scratch directory for gnuplot: {}", name,
                                std::strerror(errno)));
    path_ = name;
  }
  ~ScratchDirectory() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

// The file's content, or "" if it does not exist (gnuplot never started).
std::string read_if_present(const fs::path& path) {
  std::error_code error;
  return fs::exists(path, error) ? read_text_file(path) : std::string();
}

// The exit status the shell wrote ("1\n"), or nullopt if it wrote none.
std::optional<int> parse_exit_status(const std::string& text) {
  int status = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, status);
  if (error != std::errc() || stop == text.data()) return std::nullopt;
  return status;
}

std::string first_error_line(const std::string& log) {
  std::istringstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" ^\t") == std::string::npos) continue;
    last = line;
    if (line.find("error") != std::string::npos) return line;
  }
  return last.empty() ? "no message" : last;
}

// Seconds gnuplot may take for one figure (a figure takes well under one):
// 120, or $ILGAP_GNUPLOT_TIMEOUT, an integer in [1, 86400].
int gnuplot_time_limit() {
  const char* text = std::getenv("ILGAP_GNUPLOT_TIMEOUT");
  if (text == nullptr || *text == '\0') return 120;
  int seconds = 0;
  const std::string_view value(text);
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), seconds);
  if (error != std::errc() || end != value.data() + value.size() || seconds < 1 || seconds > 86400)
    throw InputError(
        fmt::format("ILGAP_GNUPLOT_TIMEOUT: '{}' is not a number of seconds in [1, 86400]", value));
  return seconds;
}

}  // namespace

void render_figure(const Figure& figure, const fs::path& out, ImageFormat format,
                   const fs::path& gnuplot, const std::string& command) {
  const std::string extension = to_string(format);
  const fs::path target = out / (figure.name + "." + extension);
  // Checked before gnuplot starts: a figure built from results without values.
  for (const Panel& panel : figure.panels)
    if (std::none_of(panel.series.begin(), panel.series.end(),
                     [](const Series& series) { return !series.points.empty(); }))
      throw InputError(fmt::format("{}: the results hold no values for {}{}", target.string(),
                                   figure.name,
                                   panel.title.empty() ? "" : " (panel " + panel.title + ")"));
  const int time_limit = gnuplot_time_limit();
  const ScratchDirectory scratch;
  const fs::path image = scratch / ("figure." + extension);
  const fs::path log = scratch / "gnuplot.log";
  const fs::path status = scratch / "gnuplot.status";

  const bool multi = figure.panels.size() > 1;
  std::string head = "set encoding utf8\n" + style::terminal(format) + "\n";
  head += "set output " + gnuplot_path_string(image) + "\n";
  head += "set border 3 lw 1.1\nset tics nomirror out scale 0.6\n";
  head += "set grid xtics ytics lc rgb '#e4e4e4' lw 1 dt 1\nset bars small\n";
  if (multi) {
    std::string title = figure.title;
    if (!figure.subtitle.empty()) title += "\n{/*0.82 " + figure.subtitle + "}";
    const double bottom = figure.key ? 0.2 : 0.11;
    head += fmt::format(
        "set multiplot layout {},{} title {} font ',12' margins 0.1,0.97,{},0.86 spacing 0.1,0.2\n",
        figure.rows, figure.columns, style::quote(title), bottom);
  }

  {
    IgnoreSigpipe guard;
    try {
      // Under coreutils' timeout: a gnuplot that never exits is stopped (and
      // its pipe closes, so a blocked write fails) instead of hanging ilgap.
      Gnuplot gp(fmt::format("timeout -k 5 {} ", time_limit) + shell_quote(gnuplot.string()) +
                 " >" + shell_quote(log.string()) + " 2>&1; echo $? >" +
                 shell_quote(status.string()));
      gp << head;
      for (std::size_t i = 0; i < figure.panels.size(); ++i) {
        const Panel& panel = figure.panels[i];
        std::vector<const Series*> drawn;
        for (const auto& series : panel.series)
          if (!series.points.empty()) drawn.push_back(&series);
        gp << panel_script(panel, i == 0, multi, figure);
        gp << "plot ";
        for (std::size_t k = 0; k < drawn.size(); ++k)
          gp << (k ? ", \\\n  " : "") << series_clause(*drawn[k]);
        gp << "\n";
        for (const Series* series : drawn) {
          std::vector<std::tuple<double, double, double, double>> rows;
          for (const auto& p : series->points) rows.emplace_back(p.x, p.y, p.lower, p.upper);
          gp.send1d(rows);
        }
      }
      if (multi) gp << "unset multiplot\n";
      gp << "set output\nexit\n";
      gp.flush();
    } catch (const std::ios_base::failure&) {
      // gnuplot stopped reading; its status and log below say why.
    }
  }
  const auto exit_status = parse_exit_status(read_if_present(status));
  if (exit_status == 124 || exit_status == 137)  // timeout's: stopped, or killed after -k
    throw IoError(fmt::format(
        "gnuplot ({}) did not finish drawing {} within the time limit of {} s, and was stopped "
        "(set ILGAP_GNUPLOT_TIMEOUT to change the limit)",
        gnuplot.string(), target.string(), time_limit));
  const std::string drawn = read_if_present(image);
  if (exit_status != 0 || drawn.empty())
    throw IoError(fmt::format(
        "gnuplot ({}) failed drawing {}: {} ({})", gnuplot.string(), target.string(),
        first_error_line(read_if_present(log)),
        exit_status ? fmt::format("exit status {}", *exit_status) : std::string("no exit status")));
  write_file_atomically(target, drawn);
  std::string caption = figure.name + "." + extension + ": " + figure.title + "\n\n";
  caption += figure.caption + "\n\n";
  caption += "Data: " + figure.provenance + "\n";
  caption += "Command: " + command + "\n";
  write_file_atomically(out / (figure.name + ".txt"), caption);
}

}  // namespace ilgap
