#include "ilgap/nn/mlp_io.hpp"

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/json_fields.hpp"

namespace ilgap::nn {

namespace {
constexpr const char* kFormat = "ilgap-mlp-1";
}

template <class Scalar>
nlohmann::json to_json(const Mlp<Scalar>& net, const nlohmann::json& metadata) {
  nlohmann::json layers = nlohmann::json::array();
  for (int l = 0; l < net.shape.layers(); ++l) {
    const auto w = net.weight(l);
    nlohmann::json rows = nlohmann::json::array();
    for (Eigen::Index r = 0; r < w.rows(); ++r) {
      std::vector<double> row(static_cast<std::size_t>(w.cols()));
      for (Eigen::Index c = 0; c < w.cols(); ++c) row[static_cast<std::size_t>(c)] = w(r, c);
      rows.push_back(row);
    }
    const auto b = net.bias(l);
    layers.push_back(
        {{"weights", rows}, {"bias", std::vector<double>(b.data(), b.data() + b.size())}});
  }
  return {{"format", kFormat},
          {"activation", activation_name(net.shape.activation)},
          {"sizes", net.shape.sizes},
          {"layers", layers},
          {"metadata", metadata}};
}

namespace {

template <class Scalar>
Scalar json_value(const nlohmann::json& value, const JsonLocation& where) {
  const double x = json_number(value, where);
  if constexpr (std::is_same_v<Scalar, float>) {
    if (!(std::abs(x) <= static_cast<double>(std::numeric_limits<float>::max())))
      where.fail(fmt::format("{} does not fit a float32", x));
  }
  return static_cast<Scalar>(x);
}

// A JSON array of exactly `n` numbers.
const nlohmann::json& sized_array(const nlohmann::json& value, const JsonLocation& where,
                                  std::size_t n) {
  const auto& a = json_array(value, where, "an array of numbers");
  if (a.size() != n) where.fail(fmt::format("has {} entries, expected {}", a.size(), n));
  return a;
}

}  // namespace

template <class Scalar>
Mlp<Scalar> mlp_from_json(const nlohmann::json& document, const std::string& source) {
  const JsonLocation root{source, ""};
  json_object(document, root);
  json_reject_unknown(document, {"format", "activation", "sizes", "layers", "metadata"}, root);
  const auto format = json_string(json_required(document, "format", root), root.member("format"));
  if (format != kFormat)
    root.member("format").fail(fmt::format("\"{}\" (expected \"{}\")", format, kFormat));
  MlpShape shape;
  const JsonLocation activation_at = root.member("activation");
  const auto activation = json_string(json_required(document, "activation", root), activation_at);
  if (activation != "relu" && activation != "tanh")
    activation_at.fail(fmt::format("\"{}\" (expected relu or tanh)", activation));
  shape.activation = parse_activation(activation);
  const JsonLocation sizes_at = root.member("sizes");
  const auto& sizes =
      json_array(json_required(document, "sizes", root), sizes_at, "a list of sizes");
  if (sizes.size() < 2) sizes_at.fail("needs at least an input and an output size");
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    const int n = json_int(sizes[i], sizes_at[i]);
    if (n < 1) sizes_at[i].fail(fmt::format("{} (need >= 1)", n));
    shape.sizes.push_back(n);
  }
  const JsonLocation layers_at = root.member("layers");
  const auto& layers = sized_array(json_required(document, "layers", root), layers_at,
                                   static_cast<std::size_t>(shape.layers()));
  Mlp<Scalar> net{shape, Vector<Scalar>::Zero(shape.parameter_count())};
  for (int l = 0; l < shape.layers(); ++l) {
    const auto& layer = layers[static_cast<std::size_t>(l)];
    const JsonLocation at = layers_at[static_cast<std::size_t>(l)];
    json_object(layer, at);
    json_reject_unknown(layer, {"weights", "bias"}, at);
    const auto rows_n = static_cast<std::size_t>(shape.sizes[l + 1]);
    const auto cols_n = static_cast<std::size_t>(shape.sizes[l]);
    const JsonLocation w_at = at.member("weights");
    const auto& rows = sized_array(json_required(layer, "weights", at), w_at, rows_n);
    auto w = net.weight(l);
    for (std::size_t r = 0; r < rows_n; ++r) {
      const auto& row = sized_array(rows[r], w_at[r], cols_n);
      for (std::size_t c = 0; c < cols_n; ++c)
        w(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
            json_value<Scalar>(row[c], w_at[r][c]);
    }
    const JsonLocation b_at = at.member("bias");
    const auto& bias = sized_array(json_required(layer, "bias", at), b_at, rows_n);
    for (std::size_t r = 0; r < rows_n; ++r)
      net.bias(l)[static_cast<Eigen::Index>(r)] = json_value<Scalar>(bias[r], b_at[r]);
  }
  if (document.contains("metadata")) json_object(document.at("metadata"), root.member("metadata"));
  return net;
}

template <class Scalar>
Mlp<Scalar> read_mlp(const std::filesystem::path& path) {
  return mlp_from_json<Scalar>(read_json_file(path), path.string());
}

template <class Scalar>
void write_mlp(const Mlp<Scalar>& net, const std::filesystem::path& path,
               const nlohmann::json& metadata) {
  write_file_atomically(path, to_json(net, metadata).dump(1) + "\n");
}

#define ILGAP_NN_INSTANTIATE(Scalar)                                                     \
  template nlohmann::json to_json(const Mlp<Scalar>&, const nlohmann::json&);            \
  template Mlp<Scalar> mlp_from_json<Scalar>(const nlohmann::json&, const std::string&); \
  template Mlp<Scalar> read_mlp<Scalar>(const std::filesystem::path&);                   \
  template void write_mlp(const Mlp<Scalar>&, const std::filesystem::path&, const nlohmann::json&);
ILGAP_NN_INSTANTIATE(float)
ILGAP_NN_INSTANTIATE(double)
#undef ILGAP_NN_INSTANTIATE

}  // namespace ilgap::nn
