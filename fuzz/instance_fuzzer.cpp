// Fuzz target: the instance JSON reader, as read_instance runs it
// (json::parse, parse_instance_spec, build_mdp), then the writer round trip.
#include <nlohmann/json.hpp>

#include "fuzz_limits.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(ilgap::fuzz::as_text(data, size));
  } catch (const nlohmann::json::exception&) {
    return 0;  // read_instance reports these as "invalid JSON" (InputError)
  }
  try {
    const auto spec = ilgap::parse_instance_spec(document, "fuzz.json");
    if (ilgap::step_matrices_bytes(spec.horizon, spec.states, spec.actions) >
        ilgap::fuzz::kMaxFuzzTableBytes)
      return 0;
    const auto mdp = ilgap::build_mdp(spec);
    // A valid instance must survive its own writer unchanged.
    const auto again =
        ilgap::build_mdp(ilgap::parse_instance_spec(ilgap::instance_to_json(mdp), "round-trip"));
    if (ilgap::instance_to_json(again) != ilgap::instance_to_json(mdp)) __builtin_trap();
  } catch (const ilgap::InputError&) {
  }
  return 0;
}
