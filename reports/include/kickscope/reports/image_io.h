// Image files: PNG through libpng's simplified API, JPEG through TurboJPEG. OpenCV's imgcodecs module is not
// used: it pulls in about 120 shared libraries (GDAL, DICOM, HEIF, ...) whose loading and static set-up cost every
// kickscope command about 70 ms at start, whatever it does.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include <opencv2/core.hpp>

#include "kickscope/core/result.h"

namespace kickscope::reports {

/// Largest image read, in pixels: a hostile header cannot make us allocate gigabytes.
inline constexpr uint64_t kMaxImagePixels = uint64_t{1} << 27;

/// Writes an 8-bit image with 1 (grey), 3 (BGR) or 4 (BGRA) channels as PNG (zlib's default compression).
/// Errors: "path: cannot write the image: <why>".
Status write_png(const std::string& path, const cv::Mat& image);

/// Writes an 8-bit BGR image as baseline JPEG of `quality` 1..100 (4:2:0).
/// Errors: "path: cannot write the image: <why>".
Status write_jpeg(const std::string& path, const cv::Mat& bgr, int quality);

/// A PNG or JPEG file's bytes (told apart by their signature) as an 8-bit BGR image; alpha is dropped, grey is
/// expanded, 16-bit PNG is reduced to 8 bits. Errors say what was wrong ("not a PNG or JPEG image", the
/// decoder's message, "image too large").
Result<cv::Mat> decode_image(std::span<const uint8_t> bytes);

/// Reads and decodes a PNG or JPEG file (see decode_image). Errors: "path: <why>".
Result<cv::Mat> read_image(const std::string& path);

}  // namespace kickscope::reports
