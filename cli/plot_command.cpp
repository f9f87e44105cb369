// ilgap plot RESULTS_DIR --out FIG_DIR [--format png|svg|pdf]: every figure of
// a sweep regenerated from its result files (plots/, docs/figures.md).
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "ilgap/plots.hpp"

namespace ilgap::cli {

void add_plot_command(CLI::App& app) {
  struct Options {
    std::string results, out, format = "png";
  };
  auto o = std::make_shared<Options>();
  auto* command = app.add_subcommand(
      "plot",
      "Draw every figure of a sweep from RESULTS_DIR/trials.csv and summary.json (never re-runs "
      "experiments), plus the Lemma 7 and missing-mass figures; gnuplot from PATH or "
      "$ILGAP_GNUPLOT");
  command->add_option("results", o->results,
                      "Results directory of `ilgap sweep` or `ilgap walker experiment` (omit for "
                      "the theory figures only)");
  command->add_option("--out,-o", o->out, "Figure directory (created if missing)")->required();
  command->add_option("--format,-f", o->format, "Image format")
      ->default_val("png")
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  command->callback([o] {
    PlotOptions options;
    if (!o->results.empty()) options.results = o->results;
    options.out = o->out;
    options.format = parse_image_format(o->format);
    options.command = fmt::format("ilgap plot {}--out {} --format {}",
                                  o->results.empty() ? "" : o->results + " ", o->out, o->format);
    const PlotReport report = plot_figures(options);
    for (const auto& name : report.written) std::cout << name << '.' << o->format << '\n';
    for (const auto& [name, why] : report.skipped)
      std::cerr << fmt::format("ilgap plot: not drawn: {} ({})\n", name, why);
    std::cerr << fmt::format("ilgap plot: {} figures in {} (captions FIG.txt, list index.txt)\n",
                             report.written.size(), o->out);
  });
}

}  // namespace ilgap::cli
