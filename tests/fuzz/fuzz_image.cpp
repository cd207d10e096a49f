// Fuzz target: the PNG/JPEG decoder behind `kickscope vision` (reports/image_io.h) on arbitrary bytes: an image
// or a clean error, never a crash or a huge allocation.
#include <cstdint>
#include <span>

#include "kickscope/reports/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto image = kickscope::reports::decode_image(std::span<const uint8_t>(data, size));
  if (image && (image->empty() || image->type() != CV_8UC3)) __builtin_trap();
  if (!image && image.error().message.empty()) __builtin_trap();
  return 0;
}
