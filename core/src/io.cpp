#include "ilgap/io.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string_view>
#include <utility>

#include "ilgap/csv.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/json_fields.hpp"

namespace ilgap {
namespace {

using nlohmann::json;

// Top-level fields of the instance format, in the order docs/formats.md lists them
// (and write_instance writes them). All but `parameters` are required.
const std::initializer_list<std::string_view> kInstanceFields = {
    "name",        "horizon", "states", "actions",   "initial",
    "transitions", "rewards", "expert", "parameters"};
constexpr std::string_view kOptionalField = "parameters";
constexpr std::string_view kDatasetHeader = "trajectory,t,state,action";

// ---- instance JSON: type-level parsing -------------------------------------

// `[v0, v1, ...]` with exactly `size` elements, described to the user as `shape`.
const json& to_tuple(const json& value, const JsonLocation& where, std::size_t size,
                     std::string_view shape) {
  if (!value.is_array() || value.size() != size) json_expected(where, shape, value);
  return value;
}

TransitionEntry to_transition(const json& value, const JsonLocation& where) {
  const auto& entry = to_tuple(value, where, 4, "an entry [s, a, s', p] of 4 numbers");
  return {json_int(entry[0], where[0]), json_int(entry[1], where[1]), json_int(entry[2], where[2]),
          json_number(entry[3], where[3])};
}

RewardEntry to_reward(const json& value, const JsonLocation& where) {
  const auto& entry = to_tuple(value, where, 3, "an entry [s, a, r] of 3 numbers");
  return {json_int(entry[0], where[0]), json_int(entry[1], where[1]),
          json_number(entry[2], where[2])};
}

// A JSON array whose elements each become one T by `convert`.
template <class Convert>
auto to_list(const json& value, const JsonLocation& where, std::string_view what, Convert convert) {
  std::vector<decltype(convert(value, where))> list;
  const auto& array = json_array(value, where, what);
  list.reserve(array.size());
  for (std::size_t i = 0; i < array.size(); ++i) list.push_back(convert(array[i], where[i]));
  return list;
}

// A list of per-step lists (or one shared list) of entries.
template <class Convert>
auto to_step_lists(const json& value, const JsonLocation& where, std::string_view entry,
                   Convert convert) {
  const auto what = fmt::format("a list of per-step lists of {}", entry);
  return to_list(value, where, what, [&](const json& step, const JsonLocation& at) {
    return to_list(step, at, fmt::format("a list of {}", entry), convert);
  });
}

std::map<std::string, double> to_parameters(const json& value, const JsonLocation& where) {
  if (!value.is_object()) json_expected(where, "an object of numbers", value);
  std::map<std::string, double> parameters;
  for (const auto& [key, number] : value.items())
    parameters.emplace(key, json_number(number, where.member(key)));
  return parameters;
}

std::vector<double> to_probabilities(const json& value, const JsonLocation& where) {
  return to_list(value, where, "a list of probabilities", json_number);
}

std::vector<std::vector<TransitionEntry>> to_transition_lists(const json& value,
                                                              const JsonLocation& where) {
  return to_step_lists(value, where, "[s, a, s', p] entries", to_transition);
}

std::vector<std::vector<RewardEntry>> to_reward_lists(const json& value,
                                                      const JsonLocation& where) {
  return to_step_lists(value, where, "[s, a, r] entries", to_reward);
}

std::vector<std::vector<int>> to_expert_lists(const json& value, const JsonLocation& where) {
  return to_step_lists(value, where, "actions", json_int);
}

// ---- instance JSON: writing -------------------------------------------------

bool holds_only_scalars(const json& array) {
  return std::none_of(array.begin(), array.end(),
                      [](const json& element) { return element.is_structured(); });
}

// Pretty JSON that keeps arrays of scalars on one line, so each [s, a, s', p]
// entry and each expert list reads as one row.
void write_pretty(const json& value, int indent, std::string& out) {
  const std::string inner(static_cast<std::size_t>(indent + 2), ' ');
  const std::string closing(static_cast<std::size_t>(indent), ' ');
  if (value.is_array() && holds_only_scalars(value)) {
    out += '[';
    for (std::size_t i = 0; i < value.size(); ++i) out += (i ? ", " : "") + value[i].dump();
    out += ']';
  } else if (value.is_array()) {
    out += "[\n";
    for (std::size_t i = 0; i < value.size(); ++i) {
      out += (i ? ",\n" : "") + inner;
      write_pretty(value[i], indent + 2, out);
    }
    out += '\n' + closing + ']';
  } else if (value.is_object() && !value.empty()) {
    out += "{\n";
    bool first = true;
    for (const auto& [key, element] : value.items()) {
      out += (first ? "" : ",\n") + inner + json(key).dump() + ": ";
      write_pretty(element, indent + 2, out);
      first = false;
    }
    out += '\n' + closing + '}';
  } else {
    out += value.dump();
  }
}

// The top level in the field order of docs/formats.md (json objects sort their keys).
std::string instance_text(const json& document) {
  std::string out = "{\n";
  bool first = true;
  for (const auto field : kInstanceFields) {
    if (!document.contains(field)) continue;
    out += fmt::format("{}  \"{}\": ", first ? "" : ",\n", field);
    write_pretty(document.at(std::string(field)), 2, out);
    first = false;
  }
  return out + "\n}\n";
}

// ---- dataset CSV ------------------------------------------------------------

struct DatasetRow {
  std::size_t line;
  int state, action;
};

// One record of the dataset, together with where it is.
struct CsvLine {
  const std::string& source;
  std::size_t number;
  const std::vector<std::string>& fields;

  [[noreturn]] void fail(std::string_view problem) const {
    throw InputError(fmt::format("{}: line {}: {}", source, number, problem));
  }
};

int to_count(std::string_view cell, std::string_view column, const CsvLine& line) {
  int value = 0;
  const auto* end = cell.data() + cell.size();
  const auto [stop, error] = std::from_chars(cell.data(), end, value);
  // from_chars accepts a leading '-'; a count never has one.
  if (cell.empty() || cell.front() == '-' || error != std::errc() || stop != end)
    line.fail(fmt::format("{}: expected a non-negative integer, got \"{}\"", column, cell));
  return value;
}

// The record's four counts (parse_csv has checked that there are four).
std::array<int, 4> to_cells(const CsvLine& line) {
  static constexpr std::array<std::string_view, 4> columns = {"trajectory", "t", "state", "action"};
  std::array<int, 4> values{};
  for (std::size_t i = 0; i < columns.size(); ++i)
    values[i] = to_count(line.fields[i], columns[i], line);
  return values;
}

using RowTable = std::map<std::pair<int, int>, DatasetRow>;  // (trajectory, t) -> row

RowTable read_rows(const std::vector<CsvRecord>& records, int horizon, const std::string& source) {
  RowTable rows;
  for (const CsvRecord& record : records) {
    const CsvLine line{source, record.line, record.fields};
    const auto [trajectory, t, state, action] = to_cells(line);
    if (t >= horizon) line.fail(fmt::format("t {} out of range [0, {})", t, horizon));
    const auto [existing, inserted] =
        rows.try_emplace({trajectory, t}, DatasetRow{line.number, state, action});
    if (!inserted)
      line.fail(fmt::format("duplicate row for trajectory {}, t {} (first at line {})", trajectory,
                            t, existing->second.line));
  }
  return rows;
}

// Walks the rows in (trajectory, t) order, which must be exactly
// (0, 0), (0, 1), ..., (N-1, H-1); returns the trajectory-major Dataset.
Dataset assemble(const RowTable& rows, int horizon, const std::string& source) {
  std::vector<int> states, actions;
  int trajectory = 0, t = 0;  // the pair the next row must hold
  const auto missing_row = [&] {
    return InputError(fmt::format("{}: trajectory {} has no row for t {}", source, trajectory, t));
  };
  for (const auto& [key, row] : rows) {
    const auto [row_trajectory, row_t] = key;
    if (row_trajectory != trajectory && t == 0)
      throw InputError(fmt::format(
          "{}: line {}: trajectory {} appears but trajectory {} has no rows (trajectories must "
          "be numbered 0..N-1)",
          source, row.line, row_trajectory, trajectory));
    if (row_trajectory != trajectory || row_t != t) throw missing_row();
    states.push_back(row.state);
    actions.push_back(row.action);
    if (++t == horizon) {
      ++trajectory;
      t = 0;
    }
  }
  if (t != 0) throw missing_row();
  return Dataset(horizon, std::move(states), std::move(actions));
}

// Runs a validation and prefixes its InputError with the file it concerns.
template <class Validate>
auto prefixed(const std::string& source, Validate validate) {
  try {
    return validate();
  } catch (const InputError& error) {
    throw InputError(fmt::format("{}: {}", source, error.what()));
  }
}

[[noreturn]] void fail_writing(const std::filesystem::path& path, std::string_view problem,
                               int error) {
  throw IoError(
      fmt::format("{}: cannot write: {}: {}", path.string(), problem, std::strerror(error)));
}

// A new file beside `path`, created exclusively (O_EXCL, as mkstemp does), so
// it never follows or clobbers an existing name; pid and a counter keep
// concurrent writers apart. Not mkstemp itself: its mode 0600 would make every
// new output private, where 0666 less the umask is what any program creates.
struct Temporary {
  std::filesystem::path path;
  int fd = -1;
};

Temporary create_temporary_beside(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  for (;;) {
    auto temporary = path;
    temporary += fmt::format(".tmp.{}.{}", ::getpid(), counter++);
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return {temporary, fd};
    if (errno != EEXIST) fail_writing(path, "cannot create " + temporary.string(), errno);
  }
}

// After a rename, the directory entry reaches the disk only when the directory
// is synced. Filesystems that cannot sync a directory say EINVAL.
void sync_directory_of(const std::filesystem::path& path) {
  const auto parent = path.parent_path();
  const std::filesystem::path dir = parent.empty() ? "." : parent;
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0)
    fail_writing(path, "cannot open its directory " + dir.string() + " to sync it", errno);
  const int synced = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (synced != 0 && error != EINVAL)
    fail_writing(path, "syncing its directory " + dir.string() + " failed", error);
}

// nlohmann's out_of_range.406 ("number overflow parsing '1e400'") names the
// number but not where it is: find it in the text. JSON cannot spell NaN or
// infinity, so an overflowing literal is how a writer renders one (or how a
// user writes 1e400).
std::string number_overflow_message(const std::string& text, const std::string& source,
                                    const nlohmann::json::out_of_range& error) {
  const std::string what = error.what();
  const auto open = what.find('\''), close = what.rfind('\'');
  if (open == std::string::npos || close <= open)
    return fmt::format("{}: invalid JSON: {}", source, what);
  const std::string number = what.substr(open + 1, close - open - 1);
  const auto at = text.find(number);
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; at != std::string::npos && i < at; ++i, ++column)
    if (text[i] == '\n') {
      ++line;
      column = 0;
    }
  return fmt::format(
      "{}: invalid JSON: number {} at line {}, column {} does not fit in a double "
      "(JSON has no NaN or infinity; every value must be finite)",
      source, number, line, column);
}

// "line L, column C" of the byte at `offset`, for messages.
std::string text_position(std::string_view text, std::size_t offset) {
  const auto before = text.substr(0, offset);
  const auto line = 1 + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
  const auto newline = before.rfind('\n');
  const auto column = newline == std::string_view::npos ? offset + 1 : offset - newline;
  return fmt::format("line {}, column {}", line, column);
}

// Refuses nesting deeper than kMaxJsonDepth before the parser sees the text:
// parsing is iterative, but printing a value into a message and walking it
// are recursive, and 60,000 levels overflow the stack.
void check_json_nesting(std::string_view text, const std::string& source) {
  std::size_t depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        throw InputError(fmt::format("{}: invalid JSON: nested deeper than {} levels at {}", source,
                                     kMaxJsonDepth, text_position(text, i)));
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

// A parser callback that refuses an object naming a key twice (the parser
// would keep the last value silently), with the key and the object's JSON
// pointer. Frames follow the nesting the parser reports: an object's keys
// seen so far and its current key, or an array's index.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(std::string source) : source_(std::move(source)) {}

  bool operator()(int, json::parse_event_t event, json& parsed) {
    using Event = json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        frames_->push_back({event == Event::object_start, {}, {}, 0});
        break;
      case Event::key: {
        auto& frame = frames_->back();
        frame.key = parsed.get<std::string>();
        if (!frame.keys.insert(frame.key).second)
          throw InputError(
              fmt::format("{}: invalid JSON: the object at \"{}\" names the key \"{}\" twice",
                          source_, pointer(), frame.key));
        break;
      }
      case Event::object_end:
      case Event::array_end:
        frames_->pop_back();
        element_done();
        break;
      case Event::value:
        element_done();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;
    std::size_t index;
  };

  void element_done() {
    if (!frames_->empty() && !frames_->back().object) ++frames_->back().index;
  }
  // The pointer of the innermost open object.
  std::string pointer() const {
    std::string text;
    for (std::size_t i = 0; i + 1 < frames_->size(); ++i) {
      const auto& frame = (*frames_)[i];
      text += '/' + (frame.object ? frame.key : std::to_string(frame.index));
    }
    return text.empty() ? "/" : text;
  }

  std::string source_;
  // Shared: the parser copies its callback.
  std::shared_ptr<std::vector<Frame>> frames_ = std::make_shared<std::vector<Frame>>();
};

std::string file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// The file write_file_atomically replaces, with its status if it exists: for
// a symbolic link, the file it points to (so the link stays a link).
struct OutputTarget {
  std::filesystem::path path;
  std::optional<struct stat> existing;
};

OutputTarget output_target(const std::filesystem::path& path) {
  struct stat status {};
  // Absent, or under something that is not a directory: creating the
  // temporary says why.
  if (::lstat(path.c_str(), &status) != 0) return {path, std::nullopt};
  std::filesystem::path target = path;
  if (S_ISLNK(status.st_mode)) {
    std::error_code error;
    target = std::filesystem::canonical(path, error);
    if (error || ::stat(target.c_str(), &status) != 0)
      throw InputError(
          fmt::format("{}: is a symbolic link to a missing file; ilgap writes through "
                      "a link only to an existing file",
                      path.string()));
  }
  if (!S_ISREG(status.st_mode))
    throw InputError(fmt::format("{}: is {}; ilgap writes only regular files", path.string(),
                                 file_kind(status.st_mode)));
  // Root may write anything: the mode says what the owner meant.
  if ((status.st_mode & 0222) == 0 || ::access(target.c_str(), W_OK) != 0)
    throw IoError(
        fmt::format("{}: cannot write: the file is read-only (mode {:04o}); ilgap does "
                    "not replace it",
                    path.string(), status.st_mode & 07777));
  return {target, status};
}

}  // namespace

InstanceSpec parse_instance_spec(const json& document, const std::string& source) {
  if (!document.is_object())
    throw InputError(fmt::format("{}: expected an instance object {{...}}, got {}", source,
                                 quoted_json(document)));
  const JsonLocation root{source, ""};
  json_reject_unknown(document, kInstanceFields, root);
  const auto field = [&](std::string_view key, auto convert) {
    return convert(json_required(document, key, root), root.member(key));
  };
  InstanceSpec spec;
  spec.name = field("name", json_string);
  spec.horizon = field("horizon", json_int);
  spec.states = field("states", json_int);
  spec.actions = field("actions", json_int);
  spec.initial = field("initial", to_probabilities);
  spec.transitions = field("transitions", to_transition_lists);
  spec.rewards = field("rewards", to_reward_lists);
  spec.expert = field("expert", to_expert_lists);
  if (document.contains(kOptionalField)) spec.parameters = field(kOptionalField, to_parameters);
  return spec;
}

json instance_to_json(const TabularMDP& mdp) {
  const auto spec = describe(mdp);
  json transitions = json::array(), rewards = json::array();
  for (const auto& list : spec.transitions) {
    auto& step = transitions.emplace_back(json::array());
    for (const auto& e : list) step.push_back({e.state, e.action, e.next_state, e.probability});
  }
  for (const auto& list : spec.rewards) {
    auto& step = rewards.emplace_back(json::array());
    for (const auto& e : list) step.push_back({e.state, e.action, e.reward});
  }
  json document = {{"name", spec.name},
                   {"horizon", spec.horizon},
                   {"states", spec.states},
                   {"actions", spec.actions},
                   {"initial", spec.initial},
                   {"transitions", std::move(transitions)},
                   {"rewards", std::move(rewards)},
                   {"expert", spec.expert}};
  if (!spec.parameters.empty()) document["parameters"] = spec.parameters;
  return document;
}

nlohmann::json parse_json(const std::string& text, const std::string& source) {
  if (text.size() > kMaxJsonBytes)
    throw InputError(fmt::format("{}: {} bytes, more than the {} GiB limit for JSON inputs", source,
                                 text.size(), kMaxJsonBytes >> 30));
  check_json_nesting(text, source);
  try {
    return json::parse(text, DuplicateKeyCheck(source));
  } catch (const json::out_of_range& error) {
    throw InputError(number_overflow_message(text, source, error));
  } catch (const json::exception& error) {
    // parse_error carries "at line L, column C".
    throw InputError(fmt::format("{}: invalid JSON: {}", source, error.what()));
  }
}

nlohmann::json read_json_file(const std::filesystem::path& path) {
  return parse_json(read_text_file(path, kMaxJsonBytes), path.string());
}

TabularMDP read_instance(const std::filesystem::path& path) {
  const auto source = path.string();
  const auto spec = parse_instance_spec(read_json_file(path), source);
  return prefixed(source, [&] { return build_mdp(spec); });
}

void write_instance(const TabularMDP& mdp, const std::filesystem::path& path) {
  write_file_atomically(path, instance_text(instance_to_json(mdp)));
}

Dataset parse_dataset(const std::string& text, const TabularMDP& mdp, const std::string& source) {
  const CsvTable csv = parse_csv(text, source, kDatasetHeader);
  if (csv.records.empty())
    throw InputError(
        fmt::format("{}: no data rows (a dataset needs at least one trajectory)", source));
  return checked_dataset(
      mdp, assemble(read_rows(csv.records, mdp.horizon(), source), mdp.horizon(), source), source);
}

Dataset checked_dataset(const TabularMDP& mdp, Dataset data, const std::string& source) {
  prefixed(source, [&] { check_dataset_fits(mdp, data); });
  return data;
}

Dataset read_dataset(const std::filesystem::path& path, const TabularMDP& mdp) {
  return parse_dataset(read_text_file(path), mdp, path.string());
}

std::string dataset_to_csv(const Dataset& data) {
  std::string out = fmt::format("{}\n", kDatasetHeader);
  for (int i = 0; i < data.size(); ++i)
    for (int t = 0; t < data.horizon(); ++t)
      fmt::format_to(std::back_inserter(out), "{},{},{},{}\n", i, t, data.state(i, t),
                     data.action(i, t));
  return out;
}

void write_dataset(const Dataset& data, const std::filesystem::path& path) {
  write_file_atomically(path, dataset_to_csv(data));
}

std::string read_text_file(const std::filesystem::path& path, std::uint64_t max_bytes) {
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0)
    throw InputError(fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  if (S_ISDIR(status.st_mode))
    throw InputError(fmt::format("{}: cannot read: is a directory", path.string()));
  // A pipe (a FIFO, <(...)) ends when its writer does; a device such as
  // /dev/zero may never end.
  if (!S_ISREG(status.st_mode) && !S_ISFIFO(status.st_mode))
    throw InputError(fmt::format("{}: cannot read: is {}, not a regular file or a pipe",
                                 path.string(), file_kind(status.st_mode)));
  const auto too_large = [&] {
    return InputError(
        fmt::format("{}: more than {} bytes, the limit for this input", path.string(), max_bytes));
  };
  if (S_ISREG(status.st_mode) && static_cast<std::uint64_t>(status.st_size) > max_bytes)
    throw too_large();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    throw InputError(fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  std::string content;
  if (S_ISREG(status.st_mode)) content.reserve(static_cast<std::size_t>(status.st_size));
  std::array<char, 1 << 16> buffer{};
  for (;;) {
    const auto got = ::read(fd, buffer.data(), buffer.size());
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      const int error = errno;
      ::close(fd);
      throw IoError(fmt::format("{}: read error: {}", path.string(), std::strerror(error)));
    }
    if (got == 0) break;
    content.append(buffer.data(), static_cast<std::size_t>(got));
    if (content.size() > max_bytes) {
      ::close(fd);
      throw too_large();
    }
  }
  ::close(fd);
  return content;
}

void require_distinct_output(const std::filesystem::path& output,
                             const std::filesystem::path& input) {
  struct stat out {
  }, in{};
  if (::stat(output.c_str(), &out) == 0 && ::stat(input.c_str(), &in) == 0 &&
      out.st_dev == in.st_dev && out.st_ino == in.st_ino)
    throw InputError(fmt::format("{}: is the input {} itself; writing it would destroy the input",
                                 output.string(), input.string()));
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  const OutputTarget target = output_target(path);
  const Temporary temporary = create_temporary_beside(target.path);
  const std::string name = temporary.path.string();
  // Removes the temporary, so that a failure leaves no trace beside `path`.
  const auto fail = [&](std::string_view problem, int error) {
    std::error_code ignored;
    std::filesystem::remove(temporary.path, ignored);
    fail_writing(path, problem, error);
  };
  const auto fail_open = [&](std::string_view problem) {
    const int error = errno;
    ::close(temporary.fd);
    fail(fmt::format("{} {} failed", problem, name), error);
  };
  std::string_view rest = content;
  while (!rest.empty()) {
    const auto written = ::write(temporary.fd, rest.data(), rest.size());
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) fail_open("writing");
    rest.remove_prefix(static_cast<std::size_t>(written));
  }
  // A replaced file keeps its owner (where ilgap may set it) and its mode, so
  // that a private file never becomes readable by others.
  if (target.existing) {
    // Only root may give a file away; anyone else owns what they write.
    [[maybe_unused]] const int owned =
        ::fchown(temporary.fd, target.existing->st_uid, target.existing->st_gid);
    if (::fchmod(temporary.fd, target.existing->st_mode & 07777) != 0)
      fail_open("setting the mode of");
  }
  // The data reach the disk before the name does, so a crash leaves the old
  // file or the new one, never an empty new one.
  if (::fsync(temporary.fd) != 0) fail_open("syncing");
  if (::close(temporary.fd) != 0) {
    const int error = errno;
    fail(fmt::format("closing {} failed", name), error);
  }
  if (::rename(name.c_str(), target.path.c_str()) != 0) {
    const int error = errno;
    fail(fmt::format("cannot rename {} into place", name), error);
  }
  sync_directory_of(target.path);
}

}  // namespace ilgap
