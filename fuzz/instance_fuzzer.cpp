// Fuzz target: the instance JSON reader, as read_instance runs it
// (parse_json, parse_instance_spec, build_mdp), then the writer round trip.
#include <nlohmann/json.hpp>

#include "fuzz_limits.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    // read_instance's parser, with its depth and size limits and its refusal
    // of duplicate keys.
    const nlohmann::json document =
        ilgap::parse_json(ilgap::fuzz::as_text(data, size), "fuzz.json");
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
