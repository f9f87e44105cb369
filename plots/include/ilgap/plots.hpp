#pragma once
// Figures regenerated from a sweep's result files (trials.csv, summary.json,
// sweep.json) with gnuplot, never by re-running experiments; plus the theory
// figures (Lemma 7, missing mass) computed here from the bounds module with
// fixed seeds. docs/figures.md shows every figure of the `paper` preset.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ilgap {

enum class ImageFormat { png, svg, pdf };
// "png", "svg", "pdf"; parse_image_format throws InputError for anything else.
ImageFormat parse_image_format(const std::string& name);
std::string to_string(ImageFormat format);

// Every figure is this size (pixels; PDFs at 96 dpi).
inline constexpr int kFigureWidth = 800;
inline constexpr int kFigureHeight = 560;

struct PlotOptions {
  std::optional<std::filesystem::path> results;  // a sweep directory; none: theory figures only
  std::filesystem::path out;
  ImageFormat format = ImageFormat::png;
  std::string command;  // the command line recorded in every caption file
};

struct PlotReport {
  std::vector<std::string> written;  // figure names (FIG.EXT and FIG.txt in `out`)
  std::vector<std::pair<std::string, std::string>> skipped;  // (figure, why)
};

// The gnuplot binary: $ILGAP_GNUPLOT if set (a path or a name looked up in
// PATH), else `gnuplot` in PATH. Throws InputError naming what was searched.
std::filesystem::path find_gnuplot();

// Reads the results directory (if any) completely before drawing anything, then
// writes every figure as FIG.EXT (via a temporary name, renamed when gnuplot
// succeeded) with its caption FIG.txt, and `out`/index.txt listing them.
// Throws InputError naming the file for a missing or malformed result file or
// a missing gnuplot binary; nothing is written then.
PlotReport plot_figures(const PlotOptions& options);

}  // namespace ilgap

namespace ilgap {

// The phase portrait of a walker experiment (its phase.csv, written by
// `ilgap walker compass experiment`): three panels of (angle, angular velocity)
// for both legs — the demonstrations, BC's rollouts coloured by prefix weight,
// and the replay estimate's sample (BC rollouts weighted by P_t, D2 by 1 - P_t)
// — and, if phase.csv has them, a fourth with the rollouts of RE's policy.
// Writes out/phase-portrait.EXT and its caption file; `title` heads the figure.
// Throws InputError naming the file if phase.csv is missing or malformed.
void plot_phase_portrait(const std::filesystem::path& phase_csv, const std::filesystem::path& out,
                         ImageFormat format, const std::string& title, const std::string& command);

// The moment-matching games' learning curves (curves.csv of the walker
// experiment) at one N: the measured IPM and the true return against the
// round, mean over seeds with a 95% CI, one series per estimator (MM, RE-*).
// Writes out/learning-curves.EXT and its caption file. Throws InputError
// naming the file if curves.csv is missing or malformed or has no row at N.
void plot_learning_curves(const std::filesystem::path& curves_csv, int n,
                          const std::filesystem::path& out, ImageFormat format,
                          const std::string& title, const std::string& command);

}  // namespace ilgap
