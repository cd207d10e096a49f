// PNG (libpng simplified API) and JPEG (TurboJPEG) reading and writing for OpenCV images (see image_io.h).
#include "kickscope/reports/image_io.h"

#include <png.h>
#include <turbojpeg.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <vector>

namespace kickscope::reports {

namespace {

/// Owns a TurboJPEG handle.
struct TjHandle {
  tjhandle h;
  explicit TjHandle(tjhandle handle) : h(handle) {}
  ~TjHandle() {
    if (h != nullptr) tjDestroy(h);
  }
  TjHandle(const TjHandle&) = delete;
  TjHandle& operator=(const TjHandle&) = delete;
};

/// Frees a png_image's internal state on every path (png_image_free is safe after a failed call too).
struct PngImage {
  png_image img{};
  PngImage() { img.version = PNG_IMAGE_VERSION; }
  ~PngImage() { png_image_free(&img); }
  PngImage(const PngImage&) = delete;
  PngImage& operator=(const PngImage&) = delete;
};

bool is_png(std::span<const uint8_t> b) {
  return b.size() >= 8 && png_sig_cmp(b.data(), 0, 8) == 0;
}

bool is_jpeg(std::span<const uint8_t> b) {
  return b.size() >= 3 && b[0] == 0xff && b[1] == 0xd8 && b[2] == 0xff;
}

Result<cv::Mat> decode_png(std::span<const uint8_t> bytes) {
  PngImage p;
  if (png_image_begin_read_from_memory(&p.img, bytes.data(), bytes.size()) == 0) {
    return Error{std::string("not a readable PNG image: ") + p.img.message};
  }
  if (static_cast<uint64_t>(p.img.width) * p.img.height > kMaxImagePixels) {
    return Error{"image too large (" + std::to_string(p.img.width) + " x " + std::to_string(p.img.height) + ")"};
  }
  // 16-bit samples are taken as sRGB-encoded like the 8-bit ones (libpng would otherwise assume linear data
  // and brighten them); they are simply reduced to 8 bits, as OpenCV did.
  p.img.flags |= PNG_IMAGE_FLAG_16BIT_sRGB;
  p.img.format = PNG_FORMAT_BGR;
  cv::Mat out(static_cast<int>(p.img.height), static_cast<int>(p.img.width), CV_8UC3);
  // Alpha is composited onto black, as if dropped for opaque pixels.
  const png_color black{0, 0, 0};
  if (png_image_finish_read(&p.img, &black, out.data, static_cast<png_int_32>(out.step), nullptr) == 0) {
    return Error{std::string("not a readable PNG image: ") + p.img.message};
  }
  return out;
}

Result<cv::Mat> decode_jpeg(std::span<const uint8_t> bytes) {
  TjHandle tj(tjInitDecompress());
  if (tj.h == nullptr) return Error{"cannot start the JPEG decoder"};
  int width = 0;
  int height = 0;
  int subsampling = 0;
  int colorspace = 0;
  const auto size = static_cast<unsigned long>(bytes.size());
  if (tjDecompressHeader3(tj.h, bytes.data(), size, &width, &height, &subsampling, &colorspace) != 0) {
    return Error{std::string("not a readable JPEG image: ") + tjGetErrorStr2(tj.h)};
  }
  if (width <= 0 || height <= 0) return Error{"not a readable JPEG image: no image size in its header"};
  if (static_cast<uint64_t>(width) * static_cast<uint64_t>(height) > kMaxImagePixels) {
    return Error{"image too large (" + std::to_string(width) + " x " + std::to_string(height) + ")"};
  }
  cv::Mat out(height, width, CV_8UC3);
  if (tjDecompress2(tj.h, bytes.data(), size, out.data, width, static_cast<int>(out.step), height, TJPF_BGR, 0) != 0 &&
      tjGetErrorCode(tj.h) != TJERR_WARNING) {
    return Error{std::string("not a readable JPEG image: ") + tjGetErrorStr2(tj.h)};
  }
  return out;
}

}  // namespace

Status write_png(const std::string& path, const cv::Mat& image) {
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3 && image.channels() != 4) ||
      image.empty()) {
    return Error{path + ": cannot write the image: not an 8-bit grey, BGR or BGRA image"};
  }
  PngImage p;
  p.img.width = static_cast<png_uint_32>(image.cols);
  p.img.height = static_cast<png_uint_32>(image.rows);
  p.img.format = image.channels() == 1 ? PNG_FORMAT_GRAY : image.channels() == 3 ? PNG_FORMAT_BGR : PNG_FORMAT_BGRA;
  if (png_image_write_to_file(&p.img, path.c_str(), 0, image.data, static_cast<png_int_32>(image.step), nullptr) == 0) {
    return Error{path + ": cannot write the image: " + (p.img.message[0] != '\0' ? p.img.message : "write failed")};
  }
  return Ok{};
}

Status write_jpeg(const std::string& path, const cv::Mat& bgr, int quality) {
  if (bgr.type() != CV_8UC3 || bgr.empty()) return Error{path + ": cannot write the image: not an 8-bit BGR image"};
  TjHandle tj(tjInitCompress());
  if (tj.h == nullptr) return Error{path + ": cannot write the image: cannot start the JPEG encoder"};
  unsigned char* jpeg = nullptr;
  unsigned long jpeg_size = 0;
  const int rc = tjCompress2(tj.h, bgr.data, bgr.cols, static_cast<int>(bgr.step), bgr.rows, TJPF_BGR, &jpeg,
                             &jpeg_size, TJSAMP_420, std::clamp(quality, 1, 100), 0);
  std::unique_ptr<unsigned char, decltype(&tjFree)> owned(jpeg, &tjFree);
  if (rc != 0) return Error{path + ": cannot write the image: " + tjGetErrorStr2(tj.h)};
  std::unique_ptr<std::FILE, decltype(&std::fclose)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) return Error{path + ": cannot write the image: " + std::strerror(errno)};
  if (std::fwrite(jpeg, 1, jpeg_size, f.get()) != jpeg_size || std::fflush(f.get()) != 0) {
    return Error{path + ": cannot write the image: " + std::strerror(errno)};
  }
  return Ok{};
}

Result<cv::Mat> decode_image(std::span<const uint8_t> bytes) {
  if (is_png(bytes)) return decode_png(bytes);
  if (is_jpeg(bytes)) return decode_jpeg(bytes);
  return Error{"not a PNG or JPEG image"};
}

Result<cv::Mat> read_image(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open the file"};
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Error{path + ": read error"};
  auto image = decode_image(bytes);
  if (!image) return Error{path + ": " + image.error().message};
  return image;
}

}  // namespace kickscope::reports
