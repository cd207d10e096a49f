// Anonymous memory that the kernel may back with 2 MiB pages (MADV_HUGEPAGE): for buffers filled once per run,
// whose first touch in 4 KiB pages cost a page fault each (several microseconds apiece in a virtual machine).
#pragma once

#include <cstddef>
#include <cstdint>

namespace kickscope {

/// One private anonymous mapping of whole 2 MiB pages, starting at a 2 MiB boundary, unmapped when destroyed.
/// Its bytes are zero until written. Move-only.
class HugePages {
 public:
  static constexpr size_t kPageBytes = size_t{2} << 20;

  HugePages() = default;
  /// At least `bytes` (rounded up to whole 2 MiB pages). With `reserve_only` the mapping takes address space
  /// only (MAP_NORESERVE): memory is committed as pages are touched. empty() when the mapping failed.
  explicit HugePages(size_t bytes, bool reserve_only = false);
  HugePages(HugePages&& o) noexcept;
  HugePages& operator=(HugePages&& o) noexcept;
  HugePages(const HugePages&) = delete;
  HugePages& operator=(const HugePages&) = delete;
  ~HugePages();

  bool empty() const { return data_ == nullptr; }
  uint8_t* data() const { return data_; }
  size_t size() const { return size_; }
  /// Maps the pages of [offset, offset + bytes) now, in one call (MADV_POPULATE_WRITE), instead of one fault
  /// per page at first touch; a kernel without it refuses, and the pages then fault in when touched.
  void populate(size_t offset, size_t bytes) const;

 private:
  void release();

  uint8_t* map_ = nullptr;  ///< the whole mapping (data_ rounded down to where it starts)
  size_t map_bytes_ = 0;
  uint8_t* data_ = nullptr;
  size_t size_ = 0;
};

}  // namespace kickscope
