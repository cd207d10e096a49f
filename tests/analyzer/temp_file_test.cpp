// The temporary file of the velocity spool and grid: writes and reads by offset, and a read past its end is a
// clean error, not data.
#include <gtest/gtest.h>

#include <array>
#include <cstddef>

#include "kickscope/analyzer/temp_file.h"

namespace kickscope::analysis {
namespace {

TEST(temp_file_test, round_trip_by_offset_and_a_short_read_is_an_error) {
  auto file = TempFile::create();
  ASSERT_TRUE(file) << file.error().message;
  const std::array<double, 3> a{1.5, -2.0, 3.25}, b{7.0, 8.0, 9.0};
  ASSERT_TRUE(file->write(0, std::as_bytes(std::span(a))));
  ASSERT_TRUE(file->write(sizeof a, std::as_bytes(std::span(b))));
  std::array<double, 2> got{};
  ASSERT_TRUE(file->read(2 * sizeof(double), std::as_writable_bytes(std::span(got))));
  EXPECT_EQ(got[0], 3.25);
  EXPECT_EQ(got[1], 7.0);
  std::array<double, 4> past_end{};
  const Status s = file->read(4 * sizeof(double), std::as_writable_bytes(std::span(past_end)));
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, "cannot read the temporary file: short read");
}

}  // namespace
}  // namespace kickscope::analysis
