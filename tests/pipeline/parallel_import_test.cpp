// `kickscope import -j N` keeps each finished analysis's samples in a temporary file until its match is stored:
// the tracked and offside samples it stores are those of a sequential (streaming) import, row for row.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/run.h"
#include "support/sql_rows.h"
#include "support/temp_dir.h"

namespace kickscope::pipeline {
namespace {

using kickscope::testing::sql_rows;

TEST(parallel_import, stores_the_samples_of_a_sequential_import_row_for_row) {
  kickscope::testing::TempDir dir;
  std::string logs;
  for (int i = 0; i < 3; ++i) {
    const std::string log = dir.file("m" + std::to_string(i) + ".log");
    const auto r = kickscope::testing::run_kickscope("sim --division B --players 3 --seed " + std::to_string(60 + i) +
                                                     " --duration 20 --out '" + log + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    logs += " '" + log + "'";
  }
  for (const char* jobs : {"", " -j 2"}) {
    const auto r = kickscope::testing::run_kickscope(std::string("import") + jobs + logs + " --db '" +
                                                     dir.file(*jobs == 0 ? "seq.db" : "par.db") + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  // printf("%.17g") keeps every bit of a double, so equal text is equal values.
  const char* tracked =
      "SELECT match_id, printf('%.17g', t_s), object, robot_id, printf('%.17g|%.17g|%.17g|%.17g', x_m, y_m, vx_mps, "
      "vy_mps) FROM tracked_samples ORDER BY rowid";
  const char* offside =
      "SELECT match_id, printf('%.17g', t_s), defending_team, printf('%.17g', line_x_m) FROM offside_samples "
      "ORDER BY rowid";
  for (const char* sql : {tracked, offside}) {
    const auto a = sql_rows(dir.file("seq.db"), sql);
    const auto b = sql_rows(dir.file("par.db"), sql);
    EXPECT_GT(a.size(), 100u) << sql;
    EXPECT_TRUE(a == b) << sql << ": " << a.size() << " rows sequentially, " << b.size() << " in parallel";
  }
  EXPECT_EQ(sql_rows(dir.file("par.db"), "SELECT count(DISTINCT match_id) FROM tracked_samples"),
            std::vector<std::string>{"3"});
}

}  // namespace
}  // namespace kickscope::pipeline
