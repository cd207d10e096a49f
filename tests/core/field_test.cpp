// Field geometry and zone helpers: rule-book sizes, goals, defense areas, thirds, lanes, attack frame.
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "kickscope/core/field.h"
#include "kickscope/core/units.h"

namespace kickscope {
namespace {

TEST(field_test, division_sizes_from_the_rules) {
  const auto a = ssl_2024::division_a();
  EXPECT_DOUBLE_EQ(a.length_m, 12.0);
  EXPECT_DOUBLE_EQ(a.width_m, 9.0);
  EXPECT_DOUBLE_EQ(a.goal_width_m, 1.8);
  EXPECT_DOUBLE_EQ(a.defense_width_m, 3.6);
  EXPECT_DOUBLE_EQ(a.defense_depth_m, 1.8);
  EXPECT_NEAR(a.wall_area().max_m.x() * 2, 13.4, 1e-12);
  EXPECT_NEAR(a.wall_area().max_m.y() * 2, 10.4, 1e-12);
  const auto b = ssl_2024::division_b();
  EXPECT_DOUBLE_EQ(b.length_m, 9.0);
  EXPECT_NEAR(b.wall_area().max_m.x() * 2, 10.4, 1e-12);
  EXPECT_NEAR(b.wall_area().max_m.y() * 2, 7.4, 1e-12);
  const auto j = rcj_2024::soccer_field();
  EXPECT_NEAR(j.wall_area().max_m.x() * 2, 2.43, 1e-12);
  EXPECT_NEAR(j.wall_area().max_m.y() * 2, 1.82, 1e-12);
}

TEST(field_test, goals_and_defense_areas) {
  const auto f = ssl_2024::division_b();
  const auto g = f.goal(+1);
  EXPECT_EQ(g.center_m, Vec2(4.5, 0));
  EXPECT_EQ(g.left_post_m, Vec2(4.5, 0.5));
  EXPECT_EQ(g.right_post_m, Vec2(4.5, -0.5));
  EXPECT_TRUE(f.inside_defense_area(Vec2(4.0, 0.9), +1));
  EXPECT_FALSE(f.inside_defense_area(Vec2(3.4, 0.0), +1));
  EXPECT_TRUE(f.inside_defense_area(Vec2(-4.0, -0.9), -1));
  EXPECT_FALSE(f.inside_defense_area(Vec2(4.0, 0.0), -1));
  EXPECT_DOUBLE_EQ(f.distance_to_goal(Vec2(3.5, 0.2), +1), 1.0);
  EXPECT_DOUBLE_EQ(f.distance_to_goal(Vec2(4.5, 1.5), +1), 1.0);
  EXPECT_TRUE(f.inside_field(Vec2(4.5, 3.0)));
  EXPECT_FALSE(f.inside_field(Vec2(4.51, 0.0)));
  EXPECT_TRUE(f.inside_field(Vec2(4.51, 0.0), 0.02));
}

TEST(field_test, thirds_lanes_and_near_band_follow_the_attacking_direction) {
  const auto f = ssl_2024::division_a();  // thirds at x = +-2 m
  EXPECT_EQ(f.third(Vec2(3.0, 0.0), +1), Third::kAttacking);
  EXPECT_EQ(f.third(Vec2(3.0, 0.0), -1), Third::kDefensive);
  EXPECT_EQ(f.third(Vec2(1.9, 0.0), +1), Third::kMiddle);
  // Facing +x, +y is on the left; facing -x, +y is on the right.
  EXPECT_EQ(f.lane(Vec2(0.0, 2.0), +1), Lane::kLeft);
  EXPECT_EQ(f.lane(Vec2(0.0, 2.0), -1), Lane::kRight);
  EXPECT_EQ(f.lane(Vec2(0.0, 1.7), +1), Lane::kCenter);
  EXPECT_TRUE(f.in_near_band(Vec2(4.3, 0.0), +1));
  EXPECT_FALSE(f.in_near_band(Vec2(4.1, 0.0), +1));
  EXPECT_TRUE(f.in_near_band(Vec2(-4.3, 0.0), -1));
  EXPECT_EQ(FieldGeometry::to_attack_frame(Vec2(1, 2), -1), Vec2(-1, -2));
}

TEST(units_test, conversions_and_angles) {
  EXPECT_DOUBLE_EQ(mm_to_m(1500.0), 1.5);
  EXPECT_EQ(s_to_us(1782900123.456789), 1782900123456789);
  EXPECT_NEAR(wrap_angle(3 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.5), -0.5, 1e-12);
  EXPECT_NEAR(unwrap_angle(3.1, -3.1), 3.1 + (2 * kPi - 6.2), 1e-12);
}

TEST(field_test, field_names_canonical_and_old_spellings) {
  const std::pair<const char*, FieldKind> names[] = {
      {"ssl-div-a", FieldKind::kSslDivisionA}, {"A", FieldKind::kSslDivisionA}, {"diva", FieldKind::kSslDivisionA},
      {"ssl-div-b", FieldKind::kSslDivisionB}, {"B", FieldKind::kSslDivisionB}, {"divb", FieldKind::kSslDivisionB},
      {"rcj", FieldKind::kRoboCupJunior},
  };
  for (const auto& [name, kind] : names) {
    const auto parsed = parse_field_name(name);
    ASSERT_TRUE(parsed.ok()) << name;
    EXPECT_EQ(*parsed, kind) << name;
    // The canonical name parses back to the same field and names its geometry.
    EXPECT_EQ(*parse_field_name(to_string(kind)), kind);
    EXPECT_EQ(field_geometry(kind).kind, kind);
  }
  EXPECT_DOUBLE_EQ(field_geometry(FieldKind::kSslDivisionA).length_m, 12.0);
  EXPECT_DOUBLE_EQ(field_geometry(FieldKind::kSslDivisionB).length_m, 9.0);
  EXPECT_DOUBLE_EQ(field_geometry(FieldKind::kRoboCupJunior).length_m, rcj_2024::soccer_field().length_m);
}

TEST(field_test, bad_field_name_lists_the_canonical_names) {
  for (const char* bad : {"", "C", "a", "ssl", "from-log", "RCJ", "ssl-div-c"}) {
    const auto parsed = parse_field_name(bad);
    ASSERT_FALSE(parsed.ok()) << bad;
    EXPECT_EQ(parsed.error().message, "expected ssl-div-a, ssl-div-b or rcj, got '" + std::string(bad) + "'");
  }
}

}  // namespace
}  // namespace kickscope
