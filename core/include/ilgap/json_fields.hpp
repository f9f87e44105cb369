#pragma once
// Typed access to JSON documents whose errors name the file and the field path
// (e.g. "sweep.json: grids[1].horizons[2]: expected an integer, got 2.5").

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace ilgap {

struct JsonLocation {
  std::string source;
  std::string path;

  JsonLocation operator[](std::size_t index) const;
  JsonLocation member(std::string_view key) const;
  [[noreturn]] void fail(std::string_view problem) const;
};

// A short rendering of a value for messages (one line, truncated).
std::string quoted_json(const nlohmann::json& value);
[[noreturn]] void json_expected(const JsonLocation& where, std::string_view what,
                                const nlohmann::json& got);

double json_number(const nlohmann::json& value, const JsonLocation& where);  // finite
int json_int(const nlohmann::json& value, const JsonLocation& where);        // integral, fits int
// A seed: an integer in [0, 2^64 - 1], refused (not wrapped) outside it.
std::uint64_t json_seed(const nlohmann::json& value, const JsonLocation& where);
std::string json_string(const nlohmann::json& value, const JsonLocation& where);
const nlohmann::json& json_array(const nlohmann::json& value, const JsonLocation& where,
                                 std::string_view what);
const nlohmann::json& json_object(const nlohmann::json& value, const JsonLocation& where);
// A non-empty list of distinct integers, each at least `min` (`why_min` follows the
// refusal, e.g. " (need N >= 2 to split D into D1 and D2)").
std::vector<int> json_int_list(const nlohmann::json& value, const JsonLocation& where, int min,
                               std::string_view why_min = "");
// The member `key` of an object, or an error naming it as missing.
const nlohmann::json& json_required(const nlohmann::json& object, std::string_view key,
                                    const JsonLocation& where);
// Rejects members not in `known` (catches typos such as "horizion").
void json_reject_unknown(const nlohmann::json& object,
                         std::initializer_list<std::string_view> known, const JsonLocation& where);

// Rejects an array that lists a value twice (a grid value or an estimator
// named twice would be run and counted as independent data), naming both
// positions.
void json_reject_duplicates(const nlohmann::json& array, const JsonLocation& where);

}  // namespace ilgap
