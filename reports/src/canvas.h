// Drawing helpers shared by the report figures: colours, anti-aliased text, the field, legends and plot axes.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "kickscope/core/world.h"
#include "kickscope/reports/field_view.h"

namespace kickscope::reports::detail {

// Colours, BGR.
inline const cv::Scalar kWhite(255, 255, 255);
inline const cv::Scalar kInk(40, 40, 40);  ///< text, axes, yellow's outline
inline const cv::Scalar kGrid(225, 225, 225);
inline const cv::Scalar kMuted(130, 130, 130);
inline const cv::Scalar kGrass(46, 125, 50);  ///< field carpet
inline const cv::Scalar kGoalNet(30, 30, 30);
inline const cv::Scalar kBlueTeam(220, 110, 20);   ///< blue team
inline const cv::Scalar kYellowTeam(0, 215, 255);  ///< yellow team (always drawn with a kInk outline)
inline const cv::Scalar kGoalRed(50, 40, 230);     ///< goals, offside
inline const cv::Scalar kOrange(0, 140, 255);
inline const cv::Scalar kGrey(170, 170, 170);
inline const cv::Scalar kWidePurple(200, 80, 160);  ///< shots wide of the goal

cv::Scalar team_color(TeamColor team);

enum class Align { kLeft, kCenter, kRight };

/// Hershey text with LINE_AA; `org` is the baseline point at the given alignment. Returns the text width.
int put_text(cv::Mat& img, const std::string& text, cv::Point org, double scale, const cv::Scalar& color,
             int thickness = 1, Align align = Align::kLeft);
int text_width(const std::string& text, double scale, int thickness = 1);

void dashed_line(cv::Mat& img, cv::Point a, cv::Point b, const cv::Scalar& color, int thickness, int dash_px,
                 int gap_px);

enum class Marker { kCircle, kSquare, kDiamond, kTriangle, kStar, kCross };
/// A filled marker of radius r with an outline (thickness 0: none).
void draw_marker(cv::Mat& img, cv::Point c, Marker shape, int r, const cv::Scalar& fill, const cv::Scalar& outline,
                 int outline_px);
/// A team-coloured marker; yellow gets the dark outline so it shows on the grass.
void team_marker(cv::Mat& img, cv::Point c, Marker shape, int r, TeamColor team);

cv::Point to_cv(const Pixel& p);

/// A white image of the view's size with the field drawn at true geometry (lines, goals, defense areas,
/// centre circle); `thirds` adds the third boundaries (x = +-length/6) dashed.
cv::Mat field_canvas(const FieldView& view, bool thirds);
/// Redraws the field lines only (over a heatmap).
void draw_field_lines(cv::Mat& img, const FieldView& view);

/// Title (large) and subtitle at the top of an image.
void draw_title(cv::Mat& img, const std::string& title, const std::string& subtitle);

struct LegendItem {
  std::function<void(cv::Mat&, cv::Point)> swatch;  ///< draws a ~28 px symbol centred at the point
  std::string label;
};
/// Legend entries left to right in the band [top, bottom) of the image, wrapping to a new row when full.
void draw_legend(cv::Mat& img, const std::vector<LegendItem>& items, int top);

/// Round tick positions covering [lo, hi], about `count` of them.
std::vector<double> nice_ticks(double lo, double hi, int count);
/// Round ticks whose first and last lie at or beyond lo and hi (axis limits that contain all the data).
std::vector<double> covering_ticks(double lo, double hi, int count);
std::string format_tick(double v, double step);

/// A plot area with data ranges; drawing axes with ticks and labels around it.
struct Axes {
  cv::Rect area;
  double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;
  int px(double x) const;
  int py(double y) const;
  cv::Point pt(double x, double y) const { return {px(x), py(y)}; }
};
void draw_axes(cv::Mat& img, const Axes& axes, const std::vector<double>& x_ticks, const std::vector<double>& y_ticks,
               const std::string& x_label, const std::string& y_label);
/// Minutes:seconds for a match time in seconds.
std::string mmss(double t_s);

}  // namespace kickscope::reports::detail
