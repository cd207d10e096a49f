// Colour conversions through OpenCV and the parsers for "H,S,V" and named colours.
#include "kickscope/vision/color.h"

#include <array>
#include <charconv>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace kickscope::vision {

namespace {

/// Splits `text` at `sep` into integers; empty when a part is not a whole decimal integer.
std::optional<std::vector<int>> split_ints(std::string_view text, char sep) {
  std::vector<int> out;
  size_t start = 0;
  while (true) {
    const size_t end = text.find(sep, start);
    const std::string_view part =
        text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    int v = 0;
    const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    if (part.empty() || ec != std::errc() || ptr != part.data() + part.size()) return std::nullopt;
    out.push_back(v);
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return out;
}

Result<HsvColor> checked_hsv(const std::vector<int>& v, std::string_view what) {
  const std::string w(what);
  if (v[0] < 0 || v[0] > 179) return Error{w + ": hue must be in 0..179, got " + std::to_string(v[0])};
  if (v[1] < 0 || v[1] > 255) return Error{w + ": saturation must be in 0..255, got " + std::to_string(v[1])};
  if (v[2] < 0 || v[2] > 255) return Error{w + ": value must be in 0..255, got " + std::to_string(v[2])};
  return HsvColor{v[0], v[1], v[2]};
}

}  // namespace

Bgr to_bgr(const HsvColor& hsv) {
  cv::Mat3b px(1, 1, cv::Vec3b(static_cast<uint8_t>(hsv.h), static_cast<uint8_t>(hsv.s), static_cast<uint8_t>(hsv.v)));
  cv::Mat3b out;
  cv::cvtColor(px, out, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = out(0, 0);
  return Bgr{c[0], c[1], c[2]};
}

HsvColor to_hsv(const Bgr& bgr) {
  cv::Mat3b px(1, 1, cv::Vec3b(bgr.b, bgr.g, bgr.r));
  cv::Mat3b out;
  cv::cvtColor(px, out, cv::COLOR_BGR2HSV);
  const cv::Vec3b c = out(0, 0);
  return HsvColor{c[0], c[1], c[2]};
}

Result<HsvColor> parse_hsv(std::string_view text, std::string_view what) {
  auto v = split_ints(text, ',');
  if (!v || v->size() != 3) {
    return Error{std::string(what) + ": expected H,S,V (three integers), got '" + std::string(text) + "'"};
  }
  return checked_hsv(*v, what);
}

Result<HsvColor> parse_colour(std::string_view text, std::string_view what) {
  static constexpr std::array<std::pair<std::string_view, HsvColor>, 8> kNamed{{{"red", {0, 230, 230}},
                                                                                {"orange", {12, 230, 240}},
                                                                                {"yellow", {28, 230, 240}},
                                                                                {"green", {60, 230, 200}},
                                                                                {"cyan", {90, 230, 220}},
                                                                                {"blue", {115, 230, 220}},
                                                                                {"violet", {147, 220, 230}},
                                                                                {"magenta", {165, 230, 230}}}};
  for (const auto& [name, c] : kNamed) {
    if (text == name) return c;
  }
  if (auto v = split_ints(text, ':'); v && v->size() == 3) return checked_hsv(*v, what);
  return Error{std::string(what) + ": unknown colour '" + std::string(text) +
               "' (red, orange, yellow, green, cyan, blue, violet, magenta or H:S:V)"};
}

}  // namespace kickscope::vision
