// PNG and JPEG files: lossless PNG round trips for grey, BGR and BGRA; JPEG within its loss; and clean errors
// for what is not an image, truncated files, and headers that claim absurd sizes.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <vector>

#include <zlib.h>

#include <opencv2/core.hpp>

#include "kickscope/reports/image_io.h"
#include "support/temp_dir.h"

namespace kickscope::reports {
namespace {

cv::Mat pattern(int channels) {
  cv::Mat m(37, 53, CV_8UC(channels));
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) {
      for (int c = 0; c < channels; ++c)
        m.ptr<uint8_t>(y)[x * channels + c] = static_cast<uint8_t>(x * 5 + y * 3 + c * 70);
    }
  }
  return m;
}

std::vector<uint8_t> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(image_io_test, png_round_trips_exactly) {
  testing::TempDir dir;
  const cv::Mat bgr = pattern(3);
  ASSERT_TRUE(write_png(dir.file("c.png"), bgr));
  auto back = read_image(dir.file("c.png"));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(cv::norm(*back, bgr, cv::NORM_INF), 0.0);

  // Grey comes back as three equal channels; BGRA loses its (opaque) alpha.
  const cv::Mat grey = pattern(1);
  ASSERT_TRUE(write_png(dir.file("g.png"), grey));
  back = read_image(dir.file("g.png"));
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->type(), CV_8UC3);
  std::vector<cv::Mat> planes;
  cv::split(*back, planes);
  for (const cv::Mat& p : planes) EXPECT_EQ(cv::norm(p, grey, cv::NORM_INF), 0.0);

  cv::Mat bgra = pattern(4);
  for (int y = 0; y < bgra.rows; ++y) {
    for (int x = 0; x < bgra.cols; ++x) bgra.ptr<uint8_t>(y)[4 * x + 3] = 255;
  }
  ASSERT_TRUE(write_png(dir.file("a.png"), bgra));
  back = read_image(dir.file("a.png"));
  ASSERT_TRUE(back) << back.error().message;
  cv::Mat expected;
  cv::extractChannel(bgra, planes[0], 0);
  cv::Mat parts[3];
  for (int c = 0; c < 3; ++c) cv::extractChannel(bgra, parts[c], c);
  cv::merge(parts, 3, expected);
  EXPECT_EQ(cv::norm(*back, expected, cv::NORM_INF), 0.0);
}

/// A minimal 16-bit grey PNG without gAMA or sRGB chunk (as cameras write them): signature, IHDR, IDAT, IEND.
std::vector<uint8_t> grey16_png(const std::vector<uint16_t>& row) {
  std::vector<uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  auto be32 = [](std::vector<uint8_t>& v, uint32_t x) {
    for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<uint8_t>(x >> s));
  };
  auto chunk = [&](const char* type, const std::vector<uint8_t>& data) {
    be32(out, static_cast<uint32_t>(data.size()));
    std::vector<uint8_t> body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    out.insert(out.end(), body.begin(), body.end());
    be32(out, static_cast<uint32_t>(crc32(0, body.data(), static_cast<uInt>(body.size()))));
  };
  std::vector<uint8_t> ihdr;
  be32(ihdr, static_cast<uint32_t>(row.size()));
  be32(ihdr, 1);
  ihdr.insert(ihdr.end(), {16, 0, 0, 0, 0});  // bit depth 16, grey, deflate, no filter method, no interlace
  chunk("IHDR", ihdr);
  std::vector<uint8_t> raw = {0};  // filter type none
  for (uint16_t v : row) raw.insert(raw.end(), {static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v & 0xff)});
  uLongf len = compressBound(static_cast<uLong>(raw.size()));
  std::vector<uint8_t> z(len);
  EXPECT_EQ(compress(z.data(), &len, raw.data(), static_cast<uLong>(raw.size())), Z_OK);
  z.resize(len);
  chunk("IDAT", z);
  chunk("IEND", {});
  return out;
}

TEST(image_io_test, sixteen_bit_png_is_reduced_to_eight_bits_without_a_gamma_change) {
  auto back = decode_image(grey16_png({0, 0x4000, 0x8000, 0xffff}));
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->cols, 4);
  const int expected[4] = {0, 64, 128, 255};
  for (int x = 0; x < 4; ++x) EXPECT_NEAR(back->at<cv::Vec3b>(0, x)[0], expected[x], 1) << x;
}

TEST(image_io_test, jpeg_round_trips_within_its_loss) {
  testing::TempDir dir;
  cv::Mat smooth(64, 96, CV_8UC3);
  for (int y = 0; y < smooth.rows; ++y) {
    for (int x = 0; x < smooth.cols; ++x) smooth.at<cv::Vec3b>(y, x) = cv::Vec3b(uint8_t(2 * x), uint8_t(3 * y), 128);
  }
  ASSERT_TRUE(write_jpeg(dir.file("s.jpg"), smooth, 95));
  const auto bytes = file_bytes(dir.file("s.jpg"));
  ASSERT_GT(bytes.size(), 3u);
  EXPECT_EQ(bytes[0], 0xff);
  EXPECT_EQ(bytes[1], 0xd8);
  auto back = decode_image(bytes);
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->size(), smooth.size());
  EXPECT_LT(cv::norm(*back, smooth, cv::NORM_L1) / static_cast<double>(smooth.total() * 3), 2.0);
}

TEST(image_io_test, bad_files_give_clean_errors) {
  testing::TempDir dir;
  EXPECT_EQ(read_image(dir.file("missing.png")).error().message, dir.file("missing.png") + ": cannot open the file");
  const std::vector<uint8_t> text = {'h', 'e', 'l', 'l', 'o', '\n'};
  EXPECT_EQ(decode_image(text).error().message, "not a PNG or JPEG image");
  EXPECT_EQ(decode_image({}).error().message, "not a PNG or JPEG image");

  ASSERT_TRUE(write_png(dir.file("c.png"), pattern(3)));
  std::vector<uint8_t> png = file_bytes(dir.file("c.png"));
  const std::vector<uint8_t> cut(png.begin(), png.begin() + static_cast<long>(png.size() / 2));
  auto r = decode_image(cut);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.rfind("not a readable PNG image: ", 0), 0u) << r.error().message;

  // A PNG header that claims 100000 x 100000 pixels (IHDR width and height at bytes 16..23).
  std::vector<uint8_t> huge = png;
  for (int i : {16, 20}) {
    huge[static_cast<size_t>(i)] = 0x00;
    huge[static_cast<size_t>(i) + 1] = 0x01;
    huge[static_cast<size_t>(i) + 2] = 0x86;
    huge[static_cast<size_t>(i) + 3] = 0xa0;
  }
  r = decode_image(huge);
  ASSERT_FALSE(r);  // the CRC of the altered IHDR fails first, or the size check: either way no allocation
  EXPECT_FALSE(r.error().message.empty());

  ASSERT_TRUE(write_jpeg(dir.file("c.jpg"), pattern(3), 90));
  const std::vector<uint8_t> jpg = file_bytes(dir.file("c.jpg"));
  r = decode_image(std::vector<uint8_t>(jpg.begin(), jpg.begin() + 40));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.rfind("not a readable JPEG image: ", 0), 0u) << r.error().message;

  EXPECT_EQ(write_png(dir.file("no/such/dir/x.png"), pattern(3))
                .error()
                .message.rfind(dir.file("no/such/dir/x.png") + ": cannot write the image: ", 0),
            0u);
  EXPECT_FALSE(write_png(dir.file("f.png"), cv::Mat(4, 4, CV_32FC1)));
}

}  // namespace
}  // namespace kickscope::reports
