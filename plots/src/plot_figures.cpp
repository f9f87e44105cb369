// plot_figures: read everything, build every Figure, then draw them.
#include <cstdlib>

#include <fmt/format.h>
#include <unistd.h>

#include "figures.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/plots.hpp"

namespace ilgap {
namespace fs = std::filesystem;

ImageFormat parse_image_format(const std::string& name) {
  if (name == "png") return ImageFormat::png;
  if (name == "svg") return ImageFormat::svg;
  if (name == "pdf") return ImageFormat::pdf;
  throw InputError(fmt::format("unknown image format '{}' (png, svg or pdf)", name));
}

std::string to_string(ImageFormat format) {
  switch (format) {
    case ImageFormat::png:
      return "png";
    case ImageFormat::svg:
      return "svg";
    case ImageFormat::pdf:
      return "pdf";
  }
  return "?";
}

fs::path find_gnuplot() {
  const char* named = std::getenv("ILGAP_GNUPLOT");
  const std::string wanted = named && *named ? named : "gnuplot";
  auto executable = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
  };
  if (wanted.find('/') != std::string::npos) {
    if (executable(wanted)) return wanted;
    throw InputError(
        fmt::format("gnuplot not found: ILGAP_GNUPLOT={} is not an executable file", wanted));
  }
  const char* path_variable = std::getenv("PATH");
  const std::string path = path_variable ? path_variable : "";
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find(':', start), path.size());
    const fs::path candidate =
        fs::path(end > start ? path.substr(start, end - start) : ".") / wanted;
    if (executable(candidate)) return candidate;
    start = end + 1;
  }
  throw InputError(
      fmt::format("gnuplot not found: no executable '{}' in PATH={} (install gnuplot-nox "
                  "or set ILGAP_GNUPLOT to its path)",
                  wanted, path));
}

PlotReport plot_figures(const PlotOptions& options) {
  const fs::path gnuplot = find_gnuplot();
  plots::FigureSet set;
  const bool walkers = options.results && plots::is_walker_experiment(*options.results);
  if (walkers) {
    plots::add_walker_figures(*options.results, set);
  } else if (options.results) {
    const plots::Results results = plots::load_results(*options.results);
    try {
      plots::add_rate_figures(results, set);
      plots::add_state_figures(results, set);
      plots::add_constant_figures(results, set);
      plots::add_comparison_figures(results, set);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(fmt::format("{}: malformed summary: {}",
                                   (*options.results / "summary.json").string(), e.what()));
    }
  }
  if (!walkers) plots::add_theory_figures(set);  // a walker experiment's figures are its own

  std::error_code ec;
  fs::create_directories(options.out, ec);
  if (ec || !fs::is_directory(options.out))
    throw IoError(fmt::format("{}: cannot create the figure directory: {}", options.out.string(),
                              ec ? ec.message() : "exists and is not a directory"));
  PlotReport report;
  std::string index = fmt::format("Figures written by: {}\n\n", options.command);
  for (const auto& figure : set.figures) {
    render_figure(figure, options.out, options.format, gnuplot, options.command);
    report.written.push_back(figure.name);
    index += fmt::format("{}.{}  {}\n", figure.name, to_string(options.format), figure.title);
  }
  if (!set.skipped.empty()) index += "\nNot drawn:\n";
  for (const auto& [name, why] : set.skipped) index += fmt::format("{}: {}\n", name, why);
  report.skipped = set.skipped;
  write_file_atomically(options.out / "index.txt", index);
  return report;
}

}  // namespace ilgap
