// Anonymous memory in huge pages where the kernel gives them (see kickscope/platform/huge_pages.h).
#include "kickscope/platform/huge_pages.h"

#include <sys/mman.h>

#include <utility>

namespace kickscope {

HugePages::HugePages(size_t bytes, bool reserve_only) {
  size_ = (bytes + kPageBytes - 1) / kPageBytes * kPageBytes;
  // One page more, so that whole huge pages fit from the first 2 MiB boundary on.
  map_bytes_ = size_ + kPageBytes;
  const int flags = MAP_PRIVATE | MAP_ANONYMOUS | (reserve_only ? MAP_NORESERVE : 0);
  void* at = ::mmap(nullptr, map_bytes_, PROT_READ | PROT_WRITE, flags, -1, 0);
  if (at == MAP_FAILED) {
    size_ = map_bytes_ = 0;
    return;
  }
  map_ = static_cast<uint8_t*>(at);
  const auto raw = reinterpret_cast<uintptr_t>(map_);
  data_ = reinterpret_cast<uint8_t*>((raw + kPageBytes - 1) & ~(kPageBytes - 1));
  ::madvise(data_, size_, MADV_HUGEPAGE);
}

HugePages::HugePages(HugePages&& o) noexcept
    : map_(std::exchange(o.map_, nullptr)),
      map_bytes_(std::exchange(o.map_bytes_, 0)),
      data_(std::exchange(o.data_, nullptr)),
      size_(std::exchange(o.size_, 0)) {}

HugePages& HugePages::operator=(HugePages&& o) noexcept {
  if (this != &o) {
    release();
    map_ = std::exchange(o.map_, nullptr);
    map_bytes_ = std::exchange(o.map_bytes_, 0);
    data_ = std::exchange(o.data_, nullptr);
    size_ = std::exchange(o.size_, 0);
  }
  return *this;
}

HugePages::~HugePages() {
  release();
}

void HugePages::release() {
  if (map_ != nullptr) ::munmap(map_, map_bytes_);
  map_ = data_ = nullptr;
  map_bytes_ = size_ = 0;
}

void HugePages::populate(size_t offset, size_t bytes) const {
  ::madvise(data_ + offset, bytes, MADV_POPULATE_WRITE);
}

}  // namespace kickscope
