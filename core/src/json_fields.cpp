#include "ilgap/json_fields.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>

#include "ilgap/errors.hpp"

namespace ilgap {
namespace {

// Offending values are quoted up to this length, so a message stays one line.
constexpr std::size_t kQuotedValueLength = 60;

}  // namespace

JsonLocation JsonLocation::operator[](std::size_t index) const {
  return {source, fmt::format("{}[{}]", path, index)};
}

JsonLocation JsonLocation::member(std::string_view key) const {
  return {source, path.empty() ? std::string(key) : fmt::format("{}.{}", path, key)};
}

void JsonLocation::fail(std::string_view problem) const {
  if (path.empty()) throw InputError(fmt::format("{}: {}", source, problem));
  throw InputError(fmt::format("{}: {}: {}", source, path, problem));
}

std::string quoted_json(const nlohmann::json& value) {
  auto text = value.dump();
  if (text.size() > kQuotedValueLength) text = text.substr(0, kQuotedValueLength) + "...";
  return text;
}

void json_expected(const JsonLocation& where, std::string_view what, const nlohmann::json& got) {
  where.fail(fmt::format("expected {}, got {}", what, quoted_json(got)));
}

double json_number(const nlohmann::json& value, const JsonLocation& where) {
  if (!value.is_number()) json_expected(where, "a number", value);
  const auto number = value.get<double>();
  // Text JSON cannot spell NaN or infinity, but a document built in memory can.
  if (!std::isfinite(number)) json_expected(where, "a finite number", value);
  return number;
}

// Integers must be written as integers: 3.0 is rejected, so that an index
// never silently comes from a computed float.
int json_int(const nlohmann::json& value, const JsonLocation& where) {
  if (!value.is_number_integer()) json_expected(where, "an integer", value);
  const bool fits = value.is_number_unsigned()
                        ? value.get<std::uint64_t>() <=
                              static_cast<std::uint64_t>(std::numeric_limits<int>::max())
                        : value.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                              value.get<std::int64_t>() <= std::numeric_limits<int>::max();
  if (!fits) json_expected(where, "an integer that fits in int", value);
  return value.get<int>();
}

std::string json_string(const nlohmann::json& value, const JsonLocation& where) {
  if (!value.is_string()) json_expected(where, "a string", value);
  return value.get<std::string>();
}

const nlohmann::json& json_array(const nlohmann::json& value, const JsonLocation& where,
                                 std::string_view what) {
  if (!value.is_array()) json_expected(where, what, value);
  return value;
}

const nlohmann::json& json_object(const nlohmann::json& value, const JsonLocation& where) {
  if (!value.is_object()) json_expected(where, "an object", value);
  return value;
}

std::vector<int> json_int_list(const nlohmann::json& value, const JsonLocation& where, int min,
                               std::string_view why_min) {
  json_array(value, where, "a list of integers");
  if (value.empty()) where.fail("expected at least one value");
  std::vector<int> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const int v = json_int(value[i], where[i]);
    if (v < min) where[i].fail(fmt::format("{} must be at least {}{}", v, min, why_min));
    out.push_back(v);
  }
  json_reject_duplicates(value, where);
  return out;
}

const nlohmann::json& json_required(const nlohmann::json& object, std::string_view key,
                                    const JsonLocation& where) {
  const auto it = object.find(key);
  if (it == object.end()) where.member(key).fail("missing required field");
  return *it;
}

void json_reject_unknown(const nlohmann::json& object,
                         std::initializer_list<std::string_view> known, const JsonLocation& where) {
  for (const auto& item : object.items())
    if (std::find(known.begin(), known.end(), item.key()) == known.end()) {
      std::string list;
      for (const auto k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      where.member(item.key()).fail(fmt::format("unknown field (known: {})", list));
    }
}

std::uint64_t json_seed(const nlohmann::json& value, const JsonLocation& where) {
  if (!value.is_number_integer() || (!value.is_number_unsigned() && value.get<std::int64_t>() < 0))
    json_expected(where, "a seed, an integer in [0, 2^64 - 1]", value);
  return value.get<std::uint64_t>();
}

void json_reject_duplicates(const nlohmann::json& array, const JsonLocation& where) {
  for (std::size_t i = 1; i < array.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (array[i] == array[j])
        where[i].fail(fmt::format("{} repeats {}; list each value once", quoted_json(array[i]),
                                  where[j].path));
}

}  // namespace ilgap
