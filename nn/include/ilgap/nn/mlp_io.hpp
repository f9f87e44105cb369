#pragma once
// Weight files of networks, in the style of the walker experts' files:
//   {"format": "ilgap-mlp-1", "activation": "relu", "sizes": [17, 256, 256, 6],
//    "layers": [{"weights": [[...], ...] (n_l rows of n_{l-1}), "bias": [...]}, ...],
//    "metadata": {...}}
// Numbers are written as doubles (a float network's values exactly), so a
// file read back gives the same bits. A malformed file is an InputError
// naming the source and the field, e.g. "net.json: layers[1].weights[3]: ...".

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "ilgap/nn/mlp.hpp"

namespace ilgap::nn {

template <class Scalar>
nlohmann::json to_json(const Mlp<Scalar>& net,
                       const nlohmann::json& metadata = nlohmann::json::object());

template <class Scalar>
Mlp<Scalar> mlp_from_json(const nlohmann::json& document, const std::string& source);

template <class Scalar>
Mlp<Scalar> read_mlp(const std::filesystem::path& path);

// Through ilgap::write_file_atomically.
template <class Scalar>
void write_mlp(const Mlp<Scalar>& net, const std::filesystem::path& path,
               const nlohmann::json& metadata = nlohmann::json::object());

}  // namespace ilgap::nn
