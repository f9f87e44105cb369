// Fuzz target: the dataset CSV reader (parse_dataset) against a fixed small
// instance (mm-lower-bound, N = 16, H = 5), then the writer round trip.
#include "fuzz_limits.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/io.hpp"

namespace {

const ilgap::TabularMDP& instance() {
  static const ilgap::TabularMDP mdp = [] {
    ilgap::InstanceParameters parameters;
    parameters.n = 16;
    parameters.horizon = 5;
    return ilgap::build_mdp(ilgap::mm_lower_bound(parameters));
  }();
  return mdp;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& mdp = instance();
  try {
    const auto dataset = ilgap::parse_dataset(ilgap::fuzz::as_text(data, size), mdp, "fuzz.csv");
    if (!(ilgap::parse_dataset(ilgap::dataset_to_csv(dataset), mdp, "round-trip") == dataset))
      __builtin_trap();
  } catch (const ilgap::InputError&) {
  }
  return 0;
}
