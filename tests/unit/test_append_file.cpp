// append_file.hpp: the one resume scan over results files, with one row per
// task, several keyed rows per task, no rows (a failed trial) and an open
// number of rows per task (curves); and its refusals. keep_rows: the files
// of one row per trial beside trials.csv.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "../support/run.hpp"
#include "ilgap/append_file.hpp"
#include "ilgap/errors.hpp"

using Catch::Matchers::Contains;
using ilgap::ResumePrefix;
using ilgap::scan_resume_prefix;
using ilgap::TaskRows;

namespace {

const std::string kHeader = "key,value";

// The key of a row "key,value" is its first field.
std::string first_field(std::string_view line, std::size_t) {
  return std::string(line.substr(0, line.find(',')));
}

ResumePrefix scan(const std::string& text, const std::vector<TaskRows>& tasks) {
  return scan_resume_prefix(text, "r.csv", kHeader, tasks, first_field);
}

}  // namespace

TEST_CASE("the resume scan keeps whole tasks and stops at a torn row", "[sweep][resume]") {
  const std::vector<TaskRows> tasks = {{{"a", "b"}}, {{}}, {{"c", "d"}}, {{"e", "f"}}};
  const std::string head = kHeader + "\n", first = "a,1\nb,2\n", second = "c,3\nd,4\n";
  const ResumePrefix whole = scan(head + first + second + "e,5\ne,", tasks);
  CHECK(whole.tasks == 3);  // the failed task (no rows) counts as complete
  CHECK_FALSE(whole.torn_header);
  CHECK(whole.bytes == (head + first + second).size());
  CHECK(whole.ends == std::vector<std::size_t>{(head + first).size(), (head + first).size(),
                                               (head + first + second).size()});
  // A task is complete only with all its rows.
  CHECK(scan(head + first + "c,3\n", tasks).tasks == 2);
  CHECK(scan(head, tasks).tasks == 0);
  CHECK(scan(head, tasks).bytes == head.size());
  const ResumePrefix torn = scan("key,va", tasks);
  CHECK(torn.torn_header);
  CHECK(torn.tasks == 0);
}

TEST_CASE("the resume scan refuses another header and rows out of place", "[sweep][resume]") {
  const std::vector<TaskRows> tasks = {{{"a"}}, {{"b"}}};
  CHECK_THROWS_WITH(scan("other\na,1\n", tasks),
                    Contains("r.csv: line 1: expected the header \"key,value\""));
  CHECK_THROWS_WITH(scan(kHeader + "\na,1\nc,2\n", tasks),
                    Contains("r.csv: line 3: row does not belong to this run at this position"));
  CHECK_THROWS_WITH(scan(kHeader + "\nb,1\n", tasks), Contains("r.csv: line 2:"));
}

TEST_CASE("repeated rows: a task's rows are all consecutive rows with its key", "[sweep][resume]") {
  std::vector<TaskRows> tasks = {{{"a"}, true}, {{"b"}, true}, {{"c"}, true}};
  const std::string head = kHeader + "\n", a = "a,1\na,2\na,3\n", b = "b,1\n";
  const ResumePrefix prefix = scan(head + a + b + "c,1\nc,2\nc", tasks);
  CHECK(prefix.tasks == 3);
  CHECK(prefix.ends == std::vector<std::size_t>{(head + a).size(), (head + a + b).size(),
                                                (head + a + b + "c,1\nc,2\n").size()});
  // A task with no row yet is not complete; a row of a later task is out of place.
  CHECK(scan(head + a, tasks).tasks == 1);
  CHECK_THROWS_WITH(scan(head + a + "c,1\n", tasks), Contains("r.csv: line 5:"));
}

TEST_CASE("keep_rows keeps the rows of the kept trials by their keys", "[sweep][resume]") {
  ilgap::test::TempDir dir("keep-rows");
  const auto path = dir / "timings.csv";
  const std::string head = kHeader + "\n";
  const std::vector<std::string> kept = {"a", "b", "c"};
  const auto keep = [&](const std::string& text) {
    if (!text.empty()) {
      std::ofstream(path) << text;
    } else {
      std::filesystem::remove(path);
    }
    ilgap::keep_rows(path, kHeader, kept, 1);
    return ilgap::test::slurp(path);
  };
  // Rows of a trial that runs again, and a torn row, are cut.
  CHECK(keep(head + "a,1\nb,2\nc,3\nd,4\ne,") == head + "a,1\nb,2\nc,3\n");
  // Shorter, with the first trials' rows: the last trial's row was lost.
  CHECK(keep(head + "a,1\nb,2\nc,") == head);
  // A file an earlier resume started over holds the last trials' rows: kept.
  CHECK(keep(head + "b,2\nc,3\n") == head + "b,2\nc,3\n");
  CHECK(keep(head + "c,3\nd,") == head + "c,3\n");
  // Rows that are not the kept trials' (a row lost, another run) start it over.
  CHECK(keep(head + "a,1\nc,3\n") == head);
  CHECK(keep(head + "x,1\ny,2\nz,3\n") == head);
  CHECK(keep("other\na,1\n") == head);
  CHECK(keep("") == head);  // missing
}
