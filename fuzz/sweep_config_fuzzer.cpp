// Fuzz target: the sweep-configuration reader (parse_sweep_config), which
// also builds every cell's instance.
#include <nlohmann/json.hpp>

#include "fuzz_limits.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/sweep_config.hpp"

namespace {

constexpr long kMaxFuzzHorizon = 4096;
constexpr long kMaxFuzzStates = 256;

bool exceeds_fuzz_horizon(const nlohmann::json& document) {
  if (!document.is_object() || !document.contains("grids") || !document["grids"].is_array())
    return false;
  for (const auto& grid : document["grids"]) {
    if (!grid.is_object()) continue;
    if (grid.contains("horizons") && grid["horizons"].is_array())
      for (const auto& h : grid["horizons"])
        if (h.is_number() && h.get<double>() > kMaxFuzzHorizon) return true;
    for (const char* key : {"states", "actions"})
      if (grid.contains(key) && grid[key].is_number() && grid[key].get<double>() > kMaxFuzzStates)
        return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    // load_sweep_config's parser, with its depth and size limits and its
    // refusal of duplicate keys.
    const nlohmann::json document =
        ilgap::parse_json(ilgap::fuzz::as_text(data, size), "fuzz-sweep.json");
    // Cells within the size limits are legal but slow to build under ASan
    // (docs/errors.md, "Fuzzing"): skip them so the run explores the rest.
    if (exceeds_fuzz_horizon(document)) return 0;
    (void)ilgap::parse_sweep_config(document, "fuzz-sweep.json");
  } catch (const ilgap::InputError&) {
  }
  return 0;
}
