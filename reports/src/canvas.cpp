// Drawing helpers for the report figures (see canvas.h).
#include "canvas.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "kickscope/core/text.h"

namespace kickscope::reports {

Pixel FieldView::to_px(const Vec2& pos_m) const {
  return {static_cast<int>(std::lround(center_x_px + pos_m.x() * px_per_m)),
          static_cast<int>(std::lround(center_y_px - pos_m.y() * px_per_m))};
}

int FieldView::len_px(double length_m) const {
  return std::max(1, static_cast<int>(std::lround(length_m * px_per_m)));
}

FieldView make_field_view(const FieldGeometry& field, int width_px) {
  FieldView v;
  v.field = field;
  v.width_px = width_px;
  const Rect wall = field.wall_area();
  const double wall_len_m = wall.max_m.x() - wall.min_m.x();
  const double wall_wid_m = wall.max_m.y() - wall.min_m.y();
  v.px_per_m = (width_px - 2.0 * kFieldMarginPx) / wall_len_m;
  const int field_band_px = static_cast<int>(std::lround(wall_wid_m * v.px_per_m)) + 2 * kFieldMarginPx;
  v.height_px = kTitleBandPx + field_band_px + kLegendBandPx;
  v.center_x_px = 0.5 * width_px;
  v.center_y_px = kTitleBandPx + 0.5 * field_band_px;
  return v;
}

namespace detail {

namespace {
constexpr int kFont = cv::FONT_HERSHEY_DUPLEX;
}

cv::Scalar team_color(TeamColor team) {
  switch (team) {
    case TeamColor::kBlue:
      return kBlueTeam;
    case TeamColor::kYellow:
      return kYellowTeam;
    case TeamColor::kUnknown:
      break;
  }
  return kGrey;
}

int text_width(const std::string& text, double scale, int thickness) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &baseline).width;
}

int put_text(cv::Mat& img, const std::string& text, cv::Point org, double scale, const cv::Scalar& color, int thickness,
             Align align) {
  const int w = text_width(text, scale, thickness);
  if (align == Align::kCenter) org.x -= w / 2;
  if (align == Align::kRight) org.x -= w;
  cv::putText(img, text, org, kFont, scale, color, thickness, cv::LINE_AA);
  return w;
}

void dashed_line(cv::Mat& img, cv::Point a, cv::Point b, const cv::Scalar& color, int thickness, int dash_px,
                 int gap_px) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len = std::hypot(dx, dy);
  if (len <= 0.0) return;
  for (double s = 0.0; s < len; s += dash_px + gap_px) {
    const double e = std::min(len, s + dash_px);
    const cv::Point p(static_cast<int>(std::lround(a.x + dx * s / len)),
                      static_cast<int>(std::lround(a.y + dy * s / len)));
    const cv::Point q(static_cast<int>(std::lround(a.x + dx * e / len)),
                      static_cast<int>(std::lround(a.y + dy * e / len)));
    cv::line(img, p, q, color, thickness, cv::LINE_AA);
  }
}

namespace {
std::vector<cv::Point> polygon(Marker shape, cv::Point c, int r) {
  std::vector<cv::Point> pts;
  auto at = [&](double angle_rad, double radius) {
    pts.emplace_back(static_cast<int>(std::lround(c.x + radius * std::cos(angle_rad))),
                     static_cast<int>(std::lround(c.y - radius * std::sin(angle_rad))));
  };
  switch (shape) {
    case Marker::kSquare:
      for (int k = 0; k < 4; ++k) at(CV_PI / 4 + k * CV_PI / 2, r * 1.2);
      break;
    case Marker::kDiamond:
      for (int k = 0; k < 4; ++k) at(k * CV_PI / 2, r * 1.25);
      break;
    case Marker::kTriangle:
      for (int k = 0; k < 3; ++k) at(CV_PI / 2 + k * 2 * CV_PI / 3, r * 1.3);
      break;
    case Marker::kStar:
      for (int k = 0; k < 10; ++k) at(CV_PI / 2 + k * CV_PI / 5, (k % 2 == 0) ? r * 1.5 : r * 0.65);
      break;
    case Marker::kCross:  // drawn as two strokes in draw_marker
    case Marker::kCircle:
      break;
  }
  return pts;
}
}  // namespace

void draw_marker(cv::Mat& img, cv::Point c, Marker shape, int r, const cv::Scalar& fill, const cv::Scalar& outline,
                 int outline_px) {
  if (shape == Marker::kCircle) {
    cv::circle(img, c, r, fill, cv::FILLED, cv::LINE_AA);
    if (outline_px > 0) cv::circle(img, c, r, outline, outline_px, cv::LINE_AA);
    return;
  }
  if (shape == Marker::kCross) {
    const int d = static_cast<int>(std::lround(0.85 * r)), w = std::max(3, r / 2);
    for (int pass = 0; pass < 2; ++pass) {
      const cv::Scalar& color = pass == 0 ? outline : fill;
      const int t = pass == 0 ? w + 2 * outline_px : w;
      if (pass == 0 && outline_px <= 0) continue;
      cv::line(img, c + cv::Point(-d, -d), c + cv::Point(d, d), color, t, cv::LINE_AA);
      cv::line(img, c + cv::Point(-d, d), c + cv::Point(d, -d), color, t, cv::LINE_AA);
    }
    return;
  }
  const auto pts = polygon(shape, c, r);
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{pts}, fill, cv::LINE_AA);
  if (outline_px > 0)
    cv::polylines(img, std::vector<std::vector<cv::Point>>{pts}, true, outline, outline_px, cv::LINE_AA);
}

void team_marker(cv::Mat& img, cv::Point c, Marker shape, int r, TeamColor team) {
  draw_marker(img, c, shape, r, team_color(team), team == TeamColor::kBlue ? kWhite : kInk, 2);
}

cv::Point to_cv(const Pixel& p) {
  return {p.x, p.y};
}

void draw_field_lines(cv::Mat& img, const FieldView& v) {
  const FieldGeometry& f = v.field;
  const int line_px = std::max(2, v.len_px(f.line_width_m));
  const Rect play = f.playing_area();
  cv::rectangle(img, to_cv(v.to_px(play.min_m)), to_cv(v.to_px(play.max_m)), kWhite, line_px, cv::LINE_AA);
  cv::line(img, to_cv(v.to_px({0.0, play.min_m.y()})), to_cv(v.to_px({0.0, play.max_m.y()})), kWhite, line_px,
           cv::LINE_AA);
  cv::circle(img, to_cv(v.to_px({0.0, 0.0})), v.len_px(f.center_circle_radius_m), kWhite, line_px, cv::LINE_AA);
  cv::circle(img, to_cv(v.to_px({0.0, 0.0})), line_px + 1, kWhite, cv::FILLED, cv::LINE_AA);
  for (int side : {-1, 1}) {
    const Rect d = f.defense_area(side);
    cv::rectangle(img, to_cv(v.to_px(d.min_m)), to_cv(v.to_px(d.max_m)), kWhite, line_px, cv::LINE_AA);
    const GoalMouth g = f.goal(side);
    const Vec2 back(side * (f.half_length() + f.goal_depth_m), 0.0);
    const Vec2 a(g.center_m.x(), g.right_post_m.y()), b(back.x(), g.left_post_m.y());
    // Goal interior dark, posts and back wall white and thick: the goals stand out on every map.
    cv::rectangle(img, to_cv(v.to_px(a)), to_cv(v.to_px(b)), kGoalNet, cv::FILLED, cv::LINE_AA);
    const std::array<Vec2, 4> frame = {Vec2(g.center_m.x(), g.left_post_m.y()), Vec2(back.x(), g.left_post_m.y()),
                                       Vec2(back.x(), g.right_post_m.y()), Vec2(g.center_m.x(), g.right_post_m.y())};
    for (size_t k = 0; k + 1 < frame.size(); ++k) {
      cv::line(img, to_cv(v.to_px(frame[k])), to_cv(v.to_px(frame[k + 1])), kWhite, line_px + 2, cv::LINE_AA);
    }
  }
}

cv::Mat field_canvas(const FieldView& v, bool thirds) {
  cv::Mat img(v.height_px, v.width_px, CV_8UC3, kWhite);
  const Rect wall = v.field.wall_area();
  cv::rectangle(img, to_cv(v.to_px(wall.min_m)), to_cv(v.to_px(wall.max_m)), kGrass, cv::FILLED);
  draw_field_lines(img, v);
  if (thirds) {
    const double x3 = v.field.length_m / 6.0;
    for (double x : {-x3, x3}) {
      dashed_line(img, to_cv(v.to_px({x, wall.min_m.y()})), to_cv(v.to_px({x, wall.max_m.y()})),
                  cv::Scalar(235, 235, 235), 2, 18, 12);
    }
  }
  return img;
}

void draw_title(cv::Mat& img, const std::string& title, const std::string& subtitle) {
  put_text(img, title, {kFieldMarginPx, 44}, 1.25, kInk, 2);
  if (subtitle.empty()) return;
  // Shrink a long subtitle to the image width rather than cut it.
  double scale = 0.72;
  while (scale > 0.45 && text_width(subtitle, scale) > img.cols - 2 * kFieldMarginPx) scale -= 0.02;
  put_text(img, subtitle, {kFieldMarginPx, 80}, scale, kMuted, 1);
}

void draw_legend(cv::Mat& img, const std::vector<LegendItem>& items, int top) {
  constexpr int kRowPx = 44;
  int x = kFieldMarginPx;
  int y = top + 30;
  for (const auto& item : items) {
    const int w = 40 + text_width(item.label, 0.72) + 36;
    if (x + w > img.cols - kFieldMarginPx && x > kFieldMarginPx) {
      x = kFieldMarginPx;
      y += kRowPx;
    }
    item.swatch(img, {x + 16, y - 8});
    put_text(img, item.label, {x + 40, y}, 0.72, kInk);
    x += w;
  }
}

std::vector<double> nice_ticks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!(hi > lo) || count < 1) return ticks;
  const double raw = (hi - lo) / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step) {
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  return ticks;
}

std::vector<double> covering_ticks(double lo, double hi, int count) {
  auto ticks = nice_ticks(lo, hi, count);
  if (ticks.size() < 2) return ticks;
  const double step = ticks[1] - ticks[0];
  if (ticks.front() > lo + step * 1e-9) ticks.insert(ticks.begin(), ticks.front() - step);
  if (ticks.back() < hi - step * 1e-9) ticks.push_back(ticks.back() + step);
  return ticks;
}

std::string format_tick(double v, double step) {
  // As many decimals as the step needs (0.25 -> 2), so neighbouring ticks never print alike.
  int decimals = 0;
  while (decimals < 4 &&
         std::abs(step * std::pow(10.0, decimals) - std::round(step * std::pow(10.0, decimals))) > 1e-6) {
    ++decimals;
  }
  return format_text("%.*f", decimals, v);
}

int Axes::px(double x) const {
  return area.x + static_cast<int>(std::lround((x - x0) / (x1 - x0) * area.width));
}
int Axes::py(double y) const {
  return area.y + area.height - static_cast<int>(std::lround((y - y0) / (y1 - y0) * area.height));
}

void draw_axes(cv::Mat& img, const Axes& a, const std::vector<double>& x_ticks, const std::vector<double>& y_ticks,
               const std::string& x_label, const std::string& y_label) {
  const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1.0;
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1.0;
  for (double t : y_ticks) {
    const int y = a.py(t);
    cv::line(img, {a.area.x, y}, {a.area.x + a.area.width, y}, kGrid, 1);
    cv::line(img, {a.area.x - 8, y}, {a.area.x, y}, kInk, 2);
    put_text(img, format_tick(t, y_step), {a.area.x - 14, y + 8}, 0.6, kInk, 1, Align::kRight);
  }
  for (double t : x_ticks) {
    const int x = a.px(t);
    cv::line(img, {x, a.area.y + a.area.height}, {x, a.area.y + a.area.height + 8}, kInk, 2);
    put_text(img, format_tick(t, x_step), {x, a.area.y + a.area.height + 32}, 0.6, kInk, 1, Align::kCenter);
  }
  cv::rectangle(img, a.area, kInk, 2);
  put_text(img, x_label, {a.area.x + a.area.width / 2, a.area.y + a.area.height + 66}, 0.7, kInk, 1, Align::kCenter);
  if (!y_label.empty()) {
    // Vertical text: draw horizontally on a strip and rotate it by 90 degrees.
    const int w = text_width(y_label, 0.7) + 8;
    cv::Mat strip(34, w, CV_8UC3, kWhite);
    put_text(strip, y_label, {4, 25}, 0.7, kInk);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int x = std::max(0, a.area.x - 110);
    const int y = std::max(0, a.area.y + a.area.height / 2 - w / 2);
    if (x + rotated.cols <= img.cols && y + rotated.rows <= img.rows)
      rotated.copyTo(img(cv::Rect(x, y, rotated.cols, rotated.rows)));
  }
}

std::string mmss(double t_s) {
  const int total = static_cast<int>(std::lround(std::max(0.0, t_s)));
  return format_text("%d:%02d", total / 60, total % 60);
}

}  // namespace detail
}  // namespace kickscope::reports
