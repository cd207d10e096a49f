// Velocity-tracking metrics (see velocity.h): vision to local velocity, common grid, errors, latency, segments.
#include "kickscope/analyzer/velocity.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <complex>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/FFT>

#include "kickscope/analyzer/temp_file.h"
#include "kickscope/core/units.h"

namespace kickscope::analysis {

namespace {

/// Per-axis scale of the linear thresholds (angular thresholds are 5 times the linear ones, in rad/s).
double axis_scale(Axis axis) {
  return axis == Axis::kAngular ? 5.0 : 1.0;
}

/// Whether a series varies over the points of a correlation: its variance times the count (sum_sq - sum^2 / count)
/// is more than 1e-9 of its sum of squares. Below that the one-pass variance is mostly rounding (it gave
/// correlations of 1.2 on a near-constant overlap), and the series does not vary in any sense that matters.
bool varies(double count_times_variance, double sum_sq) {
  return count_times_variance > 1e-9 * sum_sq;
}

/// The samples of a span in order, as a reader (without std::function).
struct SpanReader {
  std::span<const LocalVelocitySample> samples;
  size_t i = 0;
  bool operator()(LocalVelocitySample& out) {
    if (i >= samples.size()) return false;
    out = samples[i++];
    return true;
  }
};

/// A series interpolated linearly onto the grid t0 + k dt as it is read (k = 0, 1, ...), all three axes: NaN
/// outside the series or across gaps between samples longer than max_gap_s. `Reader` is a VelocityReader or a
/// SpanReader.
template <class Reader>
class GridCursor {
 public:
  GridCursor(Reader read, double t0, double dt, double max_gap_s)
      : read_(std::move(read)), t0_(t0), dt_(dt), max_gap_s_(max_gap_s) {
    have_a_ = read_(a_);
    have_b_ = have_a_ && read_(b_);
  }

  Vec3 next() {
    const double t = t0_ + dt_ * static_cast<double>(k_++);
    while (have_b_ && b_.t_s < t) {
      a_ = b_;
      have_b_ = read_(b_);
    }
    Vec3 out = Vec3::Constant(kNaN);
    if (!have_b_) {  // a_ is the last sample (if any)
      if (have_a_) last_time_ = a_.t_s;
      if (have_a_ && std::abs(a_.t_s - t) < 1e-9) out = a_.vel;
      return out;
    }
    if (t < a_.t_s || b_.t_s - a_.t_s > max_gap_s_) return out;
    const double span = b_.t_s - a_.t_s;
    const double u = span > 0.0 ? (t - a_.t_s) / span : 0.0;
    for (int i = 0; i < 3; ++i) out(i) = a_.vel(i) + u * (b_.vel(i) - a_.vel(i));
    return out;
  }
  /// The next `count` points into x, y and z (one array per axis; an axis without an array is not computed): the
  /// values next() gives, computed an interval between two samples at a time.
  void fill(size_t count, double* x, double* y, double* z) {
    switch ((x != nullptr ? 1 : 0) | (y != nullptr ? 2 : 0) | (z != nullptr ? 4 : 0)) {
      case 1:
        return fill_axes<true, false, false>(count, x, y, z);
      case 2:
        return fill_axes<false, true, false>(count, x, y, z);
      case 4:
        return fill_axes<false, false, true>(count, x, y, z);
      case 5:
        return fill_axes<true, false, true>(count, x, y, z);
      case 0:
        return skip(count);
      default:  // (two axes of three cost nearly what three do)
        return fill_axes<true, true, true>(count, x != nullptr ? x : scratch(count), y != nullptr ? y : scratch(count),
                                           z != nullptr ? z : scratch(count));
    }
  }
  /// Moves on by `count` points without computing them (a value depends only on its point and the samples).
  /// Not for a cursor whose last_time() is wanted.
  void skip(size_t count) { k_ += count; }
  /// The time of the series' last sample, once the grid has passed it.
  std::optional<double> last_time() const { return last_time_; }

 private:
  double* scratch(size_t count) {
    if (scratch_.size() < count) scratch_.resize(count);
    return scratch_.data();
  }
  template <bool X, bool Y, bool Z>
  void fill_axes(size_t count, double* x, double* y, double* z) {
    for (size_t i = 0; i < count;) {
      double t = t0_ + dt_ * static_cast<double>(k_);
      while (have_b_ && b_.t_s < t) {
        a_ = b_;
        have_b_ = read_(b_);
      }
      if (!have_b_ || t < a_.t_s || b_.t_s - a_.t_s > max_gap_s_) {
        const Vec3 v = next();  // (the samples are where next() moves them)
        if constexpr (X) x[i] = v.x();
        if constexpr (Y) y[i] = v.y();
        if constexpr (Z) z[i] = v.z();
        ++i;
        continue;
      }
      // The points up to b_'s time (the grid's times do not decrease) lie in [a_, b_].
      const double at = a_.t_s, bt = b_.t_s, span = bt - at;
      const double a0 = a_.vel.x(), a1 = a_.vel.y(), a2 = a_.vel.z();
      const double d0 = b_.vel.x() - a0, d1 = b_.vel.y() - a1, d2 = b_.vel.z() - a2;
      do {
        const double u = span > 0.0 ? (t - at) / span : 0.0;
        if constexpr (X) x[i] = a0 + u * d0;
        if constexpr (Y) y[i] = a1 + u * d1;
        if constexpr (Z) z[i] = a2 + u * d2;
        ++i;
        t = t0_ + dt_ * static_cast<double>(++k_);
      } while (i < count && t <= bt);
    }
  }

  Reader read_;
  double t0_, dt_, max_gap_s_;
  std::optional<double> last_time_;
  size_t k_ = 0;
  LocalVelocitySample a_, b_;    // the samples around the grid point, while have_b_
  std::vector<double> scratch_;  // the values of an axis not wanted, where all three are computed
  bool have_a_ = false, have_b_ = false;
};

/// The grid values of one series as the passes read them: windows [lo, hi) of grid points that only move forward.
class GridWindow {
 public:
  virtual ~GridWindow() = default;
  /// The values of `axis` at [lo, hi): lo <= hi <= the grid's size, hi - lo within the capacity, and lo never
  /// less than in an earlier call. Valid until a call with a larger hi.
  virtual const double* at(size_t axis, size_t lo, size_t hi) = 0;
};

/// Grid values in memory (an axis not given is empty).
class SpanWindow final : public GridWindow {
 public:
  explicit SpanWindow(std::array<std::span<const double>, 3> axes) : axes_(axes) {}
  const double* at(size_t axis, size_t lo, size_t hi) override {
    assert(lo <= hi && hi <= axes_[axis].size());
    (void)hi;
    return axes_[axis].data() + lo;
  }

 private:
  std::array<std::span<const double>, 3> axes_;
};

/// A window that keeps up to `capacity` points of each axis in `values` and slides forward: the points before the
/// requested lo are dropped when the next ones do not fit; fill() supplies the points [from, until) at
/// values[a][from - base].
class SlidingWindow : public GridWindow {
 public:
  SlidingWindow(size_t size, size_t capacity, std::array<std::vector<double>, 3>& values)
      : size_(size), capacity_(capacity), values_(values) {
    for (auto& v : values_) v.resize(capacity);
  }

  const double* at(size_t axis, size_t lo, size_t hi) final {
    assert(lo >= base_ && lo <= hi && hi <= size_ && hi - lo <= capacity_);
    if (hi > base_ + filled_) {
      if (hi > base_ + capacity_) {
        const size_t drop = std::min(lo - base_, filled_);
        for (auto& v : values_) {
          std::copy(v.begin() + static_cast<std::ptrdiff_t>(drop), v.begin() + static_cast<std::ptrdiff_t>(filled_),
                    v.begin());
        }
        filled_ -= drop;
        base_ = lo;  // (beyond everything filled when filled_ was less than lo - base_)
      }
      const size_t from = base_ + filled_, until = std::min(size_, base_ + capacity_);
      fill(from, until);
      filled_ = until - base_;
    }
    return values_[axis].data() + (lo - base_);
  }

 protected:
  /// Points [from, until) of every axis into values_[a][from - base_ ...]; from only grows from call to call.
  virtual void fill(size_t from, size_t until) = 0;
  double* slot(size_t axis, size_t point) { return values_[axis].data() + (point - base_); }

 private:
  size_t size_, capacity_;
  std::array<std::vector<double>, 3>& values_;
  size_t base_ = 0, filled_ = 0;  // values_[a][i] is grid point base_ + i, for i < filled_
};

/// Buffers of grid values that a thread keeps from one GridStore to the next (every robot's two comparisons need
/// the same few megabytes; fresh ones cost zeroing and a page fault per 4 KiB). A buffer taken keeps its old
/// contents: a store reads only what it wrote.
class SpareBuffers {
 public:
  static std::vector<double> take() {
    auto& spare = list();
    if (spare.empty()) return {};
    std::vector<double> v = std::move(spare.back());
    spare.pop_back();
    return v;
  }
  static void give_back(std::vector<double>& v) {
    auto& spare = list();
    if (v.capacity() > 0 && spare.size() < kKept) spare.push_back(std::move(v));
  }

 private:
  static constexpr size_t kKept = 12;  // two stores of 3 axes, in memory and windows
  static std::vector<std::vector<double>>& list() {
    thread_local std::vector<std::vector<double>> spare;
    return spare;
  }
};

/// The grid values of one series (3 axes), written once in order and read back through windows: in memory up to
/// `memory_points`, beyond that (all of them) in a temporary file. A file that cannot be written or read is an
/// environment failure (std::runtime_error).
class GridStore {
 public:
  explicit GridStore(size_t memory_points) : memory_points_(memory_points) {
    for (auto& m : memory_) {
      m = SpareBuffers::take();
      m.clear();
    }
    for (auto& w : window_values_) w = SpareBuffers::take();
  }
  ~GridStore() {
    for (auto& m : memory_) SpareBuffers::give_back(m);
    for (auto& w : window_values_) SpareBuffers::give_back(w);
  }
  GridStore(const GridStore&) = delete;
  GridStore& operator=(const GridStore&) = delete;

  void push(const Vec3& v) {
    if (!file_ && size_ == memory_points_) spill();
    if (file_) {
      const size_t i = size_ % kFileChunk;
      for (size_t a = 0; a < 3; ++a) chunk_[a * kFileChunk + i] = v(static_cast<Eigen::Index>(a));
      if (i + 1 == kFileChunk) write_chunk();
    } else {
      for (size_t a = 0; a < 3; ++a) memory_[a].push_back(v(static_cast<Eigen::Index>(a)));
    }
    ++size_;
  }
  size_t size() const { return size_; }
  /// Forgets the points from n on (n <= size()); no push after it.
  void truncate(size_t n) {
    assert(n <= size_);
    size_ = n;
    if (!file_) {
      for (auto& m : memory_) m.resize(n);
    }
  }

  /// A window onto the values (after the last push) that holds up to `capacity` points of each axis; one at a time.
  std::unique_ptr<GridWindow> window(size_t capacity);

 private:
  /// The file is a sequence of chunks of kFileChunk points, each axis after the other, so that a window reads
  /// each axis straight into its own buffer.
  static constexpr size_t kFileChunk = 4096;
  class FileWindow;

  void spill() {
    auto file = TempFile::create();
    if (!file) throw std::runtime_error("velocity grid: " + file.error().message);
    file_.emplace(std::move(file).value());
    chunk_.assign(3 * kFileChunk, 0.0);
    for (size_t k = 0; k < size_; ++k) {
      for (size_t a = 0; a < 3; ++a) chunk_[a * kFileChunk + k % kFileChunk] = memory_[a][k];
      if ((k + 1) % kFileChunk == 0) write_chunk();
    }
    for (auto& m : memory_) SpareBuffers::give_back(m);
    memory_ = {};
  }
  /// Writes chunk_ as chunk number chunks_written_ (full, or the last one partly filled).
  void write_chunk() {
    const auto bytes = std::as_bytes(std::span(chunk_));
    if (auto s = file_->write(chunks_written_ * bytes.size(), bytes); !s) {
      throw std::runtime_error("velocity grid: " + s.error().message);
    }
    ++chunks_written_;
  }
  /// Points [from, from + count) of `axis` (within one chunk) into out.
  void read(size_t axis, size_t from, size_t count, double* out) const {
    const size_t c = from / kFileChunk, i = from % kFileChunk;
    if (auto s = file_->read(((3 * c + axis) * kFileChunk + i) * sizeof(double),
                             std::as_writable_bytes(std::span(out, count)));
        !s) {
      throw std::runtime_error("velocity grid: " + s.error().message);
    }
  }

  size_t memory_points_;
  size_t size_ = 0;
  std::array<std::vector<double>, 3> memory_;  // while not in a file
  std::optional<TempFile> file_;               // chunks of kFileChunk points of each axis
  std::vector<double> chunk_;                  // the chunk being filled (3 x kFileChunk)
  size_t chunks_written_ = 0;
  std::array<std::vector<double>, 3> window_values_;  // FileWindow's, kept from pass to pass
};

/// A window onto a store in a file: `capacity` points of each axis in memory.
class GridStore::FileWindow final : public SlidingWindow {
 public:
  /// `values` (the store's, reused by every pass) holds `capacity` points per axis.
  FileWindow(const GridStore& store, size_t capacity, std::array<std::vector<double>, 3>& values)
      : SlidingWindow(store.size(), capacity, values), store_(store) {}

 private:
  void fill(size_t from, size_t until) override {
    while (from < until) {
      const size_t count = std::min(until, (from / kFileChunk + 1) * kFileChunk) - from;
      for (size_t a = 0; a < 3; ++a) store_.read(a, from, count, slot(a, from));
      from += count;
    }
  }

  const GridStore& store_;
};

std::unique_ptr<GridWindow> GridStore::window(size_t capacity) {
  if (!file_) {
    return std::make_unique<SpanWindow>(std::array<std::span<const double>, 3>{memory_[0], memory_[1], memory_[2]});
  }
  // The last chunk, partly filled, unless the points left after a truncation are all in chunks written before.
  if (size_ > chunks_written_ * kFileChunk) write_chunk();
  return std::make_unique<FileWindow>(*this, capacity, window_values_);
}

/// The grid of a series held in memory, computed again as it is read (the cursor of pass 0 over the same samples
/// gives the same values): `capacity` points of each axis in `values`, no copy of the whole grid.
class RegeneratedWindow final : public SlidingWindow {
 public:
  /// Only the `axes` given are computed (the others must not be asked for).
  RegeneratedWindow(std::span<const LocalVelocitySample> samples, double t0, double dt, double max_gap_s, size_t n,
                    size_t capacity, std::array<std::vector<double>, 3>& values, std::array<bool, 3> axes)
      : SlidingWindow(n, capacity, values), cursor_(SpanReader{samples}, t0, dt, max_gap_s), axes_(axes) {}

 private:
  void fill(size_t from, size_t until) override {
    if (next_ < from) cursor_.skip(from - next_);  // points no window asked for
    if (until > from) {
      cursor_.fill(until - from, axes_[0] ? slot(0, from) : nullptr, axes_[1] ? slot(1, from) : nullptr,
                   axes_[2] ? slot(2, from) : nullptr);
    }
    next_ = until;
  }

  GridCursor<SpanReader> cursor_;
  std::array<bool, 3> axes_;
  size_t next_ = 0;  // the cursor's next grid point
};

/// The block layout of the frequency-domain sums (LagSums): blocks of `block` reference points meet the
/// nfft = block + 2 max_lag measured points within max_lag of them. Every pass reads its series in such blocks.
struct Blocks {
  size_t nfft = 0, block = 0;
};

Blocks blocks_for(size_t n, long max_lag) {
  const auto lags = static_cast<size_t>(2 * max_lag + 1);
  size_t nfft = std::bit_ceil(std::max<size_t>(4 * lags, 64));
  if (n + lags - 1 < nfft) nfft = std::bit_ceil(std::max<size_t>(n + lags - 1, 16));  // one block holds it all
  return {nfft, nfft - (lags - 1)};
}

/// The measured points a block of reference points [start, end) meets: within max_lag of it.
std::pair<size_t, size_t> around(size_t start, size_t end, size_t n, size_t margin) {
  return {start >= margin ? start - margin : 0, std::min(n, end + margin)};
}

/// The normalised cross-correlation of `DirectSums` for every lag in [-max_lag, max_lag] (index lag + max_lag),
/// from its six sums per lag: the count, and the sums of r, r^2, m, m^2 and r m, over the points where both
/// exist. Each sum is a cross-correlation of two series that are zero where a value is missing. They are computed
/// in blocks of nfft - 2 max_lag reference points against the measured points within max_lag of the block
/// (overlap-save), with the spectra's products summed over the blocks and one inverse transform per sum:
/// O(n log nfft) instead of the direct O(n max_lag). Where one side of a block is complete, its presence is the
/// same box in every such block, so the other side's values and squares are summed over those blocks first (in the
/// time domain for the squares) and transformed once: a complete block costs two transforms, not six. Accurate to
/// rounding (about 1e-12 of the correlation). The blocks are added in order, as a pass reads them.
class LagSums {
 public:
  using Complex = std::complex<double>;
  using Spectrum = std::vector<Complex>;

  LagSums(size_t n, long max_lag)
      : n_(n),
        m_lag_(static_cast<size_t>(max_lag)),
        lags_(static_cast<size_t>(2 * max_lag + 1)),
        blocks_(blocks_for(n, max_lag)),
        bins_(blocks_.nfft / 2 + 1) {
    fft_.SetFlag(Eigen::FFT<double>::HalfSpectrum);
    ref_box_ = box(blocks_.block);
    meas_box_ = box(blocks_.nfft);
    for (Spectrum* s : {&rm_, &r_, &rr_, &m_, &mm_, &count_, &r_full_meas_, &m_full_ref_}) s->assign(bins_, 0.0);
    for (auto* v : {&rr_full_meas_, &mm_full_ref_, &r0_, &r2_, &wr_, &m0_, &m2_, &wm_}) v->assign(blocks_.nfft, 0.0);
  }

  /// Adds the block of reference points at `start` (the next multiple of the block length): `ref` holds them,
  /// `meas` the measured points around(start, start + block, n, max_lag).
  void add(size_t start, const double* ref, const double* meas) {
    const size_t nfft = blocks_.nfft, block = blocks_.block;
    // The block's reference points in the grid: [0, ref_n); the measured points meas[start - max_lag + j] (the
    // block's points and max_lag on either side) in the grid: j in [m_first, m_end), at meas[j - m_first]. Missing
    // points are 0 in the values and squares, and 0 in the presence (computed only where a side is not complete).
    const size_t ref_n = std::min(block, n_ - start);
    const size_t m_first = start >= m_lag_ ? 0 : m_lag_ - start;
    const size_t m_end = std::min(nfft, n_ + m_lag_ - start);
    bool ref_full = ref_n == block, meas_full = m_first == 0 && m_end == nfft;
    for (size_t j = 0; j < ref_n; ++j) {
      const double x = ref[j];
      const bool have = !std::isnan(x);
      ref_full = ref_full && have;
      r0_[j] = have ? x : 0.0;
      r2_[j] = have ? x * x : 0.0;
    }
    std::fill(r0_.begin() + static_cast<std::ptrdiff_t>(ref_n), r0_.end(), 0.0);
    std::fill(r2_.begin() + static_cast<std::ptrdiff_t>(ref_n), r2_.end(), 0.0);
    std::fill_n(m0_.begin(), m_first, 0.0);
    std::fill_n(m2_.begin(), m_first, 0.0);
    for (size_t j = m_first; j < m_end; ++j) {
      const double y = meas[j - m_first];
      const bool have = !std::isnan(y);
      meas_full = meas_full && have;
      m0_[j] = have ? y : 0.0;
      m2_[j] = have ? y * y : 0.0;
    }
    std::fill(m0_.begin() + static_cast<std::ptrdiff_t>(m_end), m0_.end(), 0.0);
    std::fill(m2_.begin() + static_cast<std::ptrdiff_t>(m_end), m2_.end(), 0.0);
    if (!ref_full) {
      for (size_t j = 0; j < nfft; ++j) wr_[j] = j < ref_n && !std::isnan(ref[j]) ? 1.0 : 0.0;
    }
    if (!meas_full) {
      for (size_t j = 0; j < nfft; ++j)
        wm_[j] = j >= m_first && j < m_end && !std::isnan(meas[j - m_first]) ? 1.0 : 0.0;
    }
    const Spectrum fr = transform(r0_), fm = transform(m0_);
    mac(rm_, fr, fm);
    const Spectrum fwr = ref_full ? Spectrum() : transform(wr_);
    const Spectrum fwm = meas_full ? Spectrum() : transform(wm_);
    if (meas_full) {
      for (size_t k = 0; k < bins_; ++k) r_full_meas_[k] += fr[k];
      for (size_t j = 0; j < nfft; ++j) rr_full_meas_[j] += r2_[j];
    } else {
      mac(r_, fr, fwm);
      mac(rr_, transform(r2_), fwm);
    }
    if (ref_full) {
      for (size_t k = 0; k < bins_; ++k) m_full_ref_[k] += fm[k];
      for (size_t j = 0; j < nfft; ++j) mm_full_ref_[j] += m2_[j];
    } else {
      mac(m_, fwr, fm);
      mac(mm_, fwr, transform(m2_));
    }
    if (ref_full && meas_full) {
      blocks_both_full_ += 1.0;
    } else {
      mac(count_, ref_full ? ref_box_ : fwr, meas_full ? meas_box_ : fwm);
    }
  }

  /// After the last block: the correlations (NaN where a lag has none).
  std::vector<double> correlations() {
    mac(r_, r_full_meas_, meas_box_);
    mac(rr_, transform(rr_full_meas_), meas_box_);
    mac(m_, ref_box_, m_full_ref_);
    mac(mm_, ref_box_, transform(mm_full_ref_));
    for (size_t k = 0; k < bins_; ++k) count_[k] += blocks_both_full_ * std::conj(ref_box_[k]) * meas_box_[k];
    const std::vector<double> s_rm = inverse(rm_), s_r = inverse(r_), s_rr = inverse(rr_), s_m = inverse(m_),
                              s_mm = inverse(mm_), s_count = inverse(count_);
    std::vector<double> out(lags_, kNaN);
    for (size_t d = 0; d < lags_; ++d) {
      const double c = std::round(s_count[d]);
      if (c < 3.0) continue;
      const double cov = s_rm[d] - s_r[d] * s_m[d] / c;
      const double vr = s_rr[d] - s_r[d] * s_r[d] / c;
      const double vm = s_mm[d] - s_m[d] * s_m[d] / c;
      if (!varies(vr, s_rr[d]) || !varies(vm, s_mm[d])) continue;
      out[d] = cov / std::sqrt(vr * vm);
    }
    return out;
  }

 private:
  Spectrum transform(const std::vector<double>& x) {
    Spectrum f;
    fft_.fwd(f, x);
    return f;
  }
  std::vector<double> inverse(const Spectrum& f) {
    std::vector<double> x;
    fft_.inv(x, f, static_cast<Eigen::Index>(blocks_.nfft));
    return x;
  }
  Spectrum box(size_t len) {
    std::vector<double> x(blocks_.nfft, 0.0);
    std::fill_n(x.begin(), len, 1.0);
    return transform(x);
  }
  void mac(Spectrum& acc, const Spectrum& x, const Spectrum& y) const {
    for (size_t k = 0; k < bins_; ++k) acc[k] += std::conj(x[k]) * y[k];
  }

  size_t n_, m_lag_, lags_;
  Blocks blocks_;
  size_t bins_;
  Eigen::FFT<double> fft_;
  Spectrum ref_box_, meas_box_;
  Spectrum rm_, r_, rr_, m_, mm_, count_;
  // Sums over the blocks whose other side is complete: spectra of r and m, squares in the time domain.
  Spectrum r_full_meas_, m_full_ref_;
  std::vector<double> rr_full_meas_, mm_full_ref_;
  double blocks_both_full_ = 0.0;
  std::vector<double> r0_, r2_, wr_, m0_, m2_, wm_;  // one block's series, zero where missing
};

/// Pearson's r of ref[k] and meas[k + lag] over the points where both exist, summed directly in order of k.
struct DirectSums {
  double sr = 0, sm = 0, srr = 0, smm = 0, srm = 0;
  long count = 0;

  void add(double r, double m) {
    if (std::isnan(r) || std::isnan(m)) return;
    sr += r;
    sm += m;
    srr += r * r;
    smm += m * m;
    srm += r * m;
    ++count;
  }
  double correlation() const {
    if (count < 3) return kNaN;
    const double c = static_cast<double>(count);
    const double cov = srm - sr * sm / c;
    const double vr = srr - sr * sr / c;
    const double vm = smm - sm * sm / c;
    if (!varies(vr, srr) || !varies(vm, smm)) return kNaN;
    return cov / std::sqrt(vr * vm);
  }
};

/// The lags whose direct correlation decides the peak: every lag within kCandidateMargin of the frequency-domain
/// maximum (about a million times their error), in order; none where no lag has a value (then neither has the
/// direct search, but for a variance within rounding of the threshold of `varies`, and searching directly would
/// cost O(n max_lag) for nothing).
std::vector<long> candidate_lags(const std::vector<double>& approx, long max_lag) {
  constexpr double kCandidateMargin = 1e-6;
  double best = kNaN;
  for (double c : approx) {
    if (!std::isnan(c) && !(c <= best)) best = c;
  }
  std::vector<long> out;
  if (std::isnan(best)) return out;
  for (long lag = -max_lag; lag <= max_lag; ++lag) {
    if (approx[static_cast<size_t>(lag + max_lag)] >= best - kCandidateMargin) out.push_back(lag);
  }
  return out;
}

/// The candidates and their neighbours within [-max_lag, max_lag], in order: the lags pick_peak reads.
std::vector<long> lags_to_check(const std::vector<long>& candidates, long max_lag) {
  std::vector<long> out;
  for (long lag : candidates) {
    for (long l = std::max(lag - 1, -max_lag); l <= std::min(lag + 1, max_lag); ++l) {
      if (out.empty() || out.back() < l) out.push_back(l);
    }
  }
  return out;
}

/// The peak among the candidates (the first of equal maxima), from the direct correlations `exact` (index
/// lag + max_lag) of lags_to_check.
std::optional<LagPeak> pick_peak(const std::vector<long>& candidates, const std::vector<double>& exact, long max_lag) {
  std::optional<LagPeak> peak;
  for (long lag : candidates) {
    const double e = exact[static_cast<size_t>(lag + max_lag)];
    if (!std::isnan(e) && (!peak || e > peak->at)) peak = LagPeak{lag, e, kNaN, kNaN};
  }
  if (!peak) return std::nullopt;
  if (peak->lag > -max_lag) peak->before = exact[static_cast<size_t>(peak->lag - 1 + max_lag)];
  if (peak->lag < max_lag) peak->after = exact[static_cast<size_t>(peak->lag + 1 + max_lag)];
  return peak;
}

/// The points of the chunk [c, ce) into the sums of G lags: ref r (grid points from c), meas m (from mlo); each
/// lag's points k in [max(0, -lag), min(n, n - lag)) within the chunk, added in order of k. The points all G lags
/// share are added to all of them at once.
template <size_t G>
void add_lags(const double* r, const double* m, size_t c, size_t ce, size_t mlo, long n, const long* lags,
              DirectSums* sums) {
  std::array<DirectSums, G> s;
  std::array<long, G> kb, ke;
  long common_b = std::numeric_limits<long>::min(), common_e = std::numeric_limits<long>::max();
  for (size_t g = 0; g < G; ++g) {
    s[g] = sums[g];
    kb[g] = std::max(static_cast<long>(c), -lags[g]);
    ke[g] = std::min(static_cast<long>(ce), n - lags[g]);
    common_b = std::max(common_b, kb[g]);
    common_e = std::min(common_e, ke[g]);
  }
  const auto one = [&](size_t g, long k) {
    s[g].add(r[static_cast<size_t>(k) - c], m[static_cast<size_t>(k + lags[g]) - mlo]);
  };
  if (common_b >= common_e) {  // (nothing shared: each lag alone)
    for (size_t g = 0; g < G; ++g) {
      for (long k = kb[g]; k < ke[g]; ++k) one(g, k);
    }
  } else {
    for (size_t g = 0; g < G; ++g) {
      for (long k = kb[g]; k < common_b; ++k) one(g, k);
    }
    for (long k = common_b; k < common_e; ++k) {
      const double rk = r[static_cast<size_t>(k) - c];
      if (std::isnan(rk)) continue;
      for (size_t g = 0; g < G; ++g) s[g].add(rk, m[static_cast<size_t>(k + lags[g]) - mlo]);
    }
    for (size_t g = 0; g < G; ++g) {
      for (long k = common_e; k < ke[g]; ++k) one(g, k);
    }
  }
  for (size_t g = 0; g < G; ++g) sums[g] = s[g];
}

/// One pass: the direct correlations of `lags[axis]` (sorted) of each axis, index lag + max_lag (NaN elsewhere).
std::array<std::vector<double>, 3> direct_correlations(GridWindow& ref, GridWindow& meas, size_t n, long max_lag,
                                                       size_t chunk, const std::array<std::vector<long>, 3>& lags) {
  std::array<std::vector<DirectSums>, 3> sums;
  for (size_t a = 0; a < 3; ++a) sums[a].resize(lags[a].size());
  const auto m_lag = static_cast<size_t>(max_lag);
  const auto ln = static_cast<long>(n);
  for (size_t c = 0; c < n; c += chunk) {
    const size_t ce = std::min(n, c + chunk);
    const auto [mlo, mhi] = around(c, ce, n, m_lag);
    for (size_t a = 0; a < 3; ++a) {
      if (lags[a].empty()) continue;
      const double* r = ref.at(a, c, ce);
      const double* m = meas.at(a, mlo, mhi);
      // Up to four lags at a time over the points they share (independent sums: no chain of additions waits for
      // another), each lag's own first and last points alone; every sum still adds its points in order of k.
      for (size_t i = 0; i < lags[a].size();) {
        const size_t g = std::min<size_t>(4, lags[a].size() - i);
        switch (g) {
          case 4:
            add_lags<4>(r, m, c, ce, mlo, ln, &lags[a][i], &sums[a][i]);
            break;
          case 3:
            add_lags<3>(r, m, c, ce, mlo, ln, &lags[a][i], &sums[a][i]);
            break;
          case 2:
            add_lags<2>(r, m, c, ce, mlo, ln, &lags[a][i], &sums[a][i]);
            break;
          default:
            add_lags<1>(r, m, c, ce, mlo, ln, &lags[a][i], &sums[a][i]);
            break;
        }
        i += g;
      }
    }
  }
  std::array<std::vector<double>, 3> out;
  for (size_t a = 0; a < 3; ++a) {
    out[a].assign(static_cast<size_t>(2 * max_lag + 1), kNaN);
    for (size_t i = 0; i < lags[a].size(); ++i) {
      out[a][static_cast<size_t>(lags[a][i] + max_lag)] = sums[a][i].correlation();
    }
  }
  return out;
}

}  // namespace

std::optional<LagPeak> correlation_peak(std::span<const double> ref, std::span<const double> meas, long max_lag) {
  assert(ref.size() == meas.size() && max_lag >= 0);
  const size_t n = ref.size();
  SpanWindow r({ref, {}, {}}), m({meas, {}, {}});
  LagSums sums(n, max_lag);
  const size_t block = blocks_for(n, max_lag).block;
  for (size_t start = 0; start < n; start += block) {
    const size_t end = std::min(n, start + block);
    const auto [mlo, mhi] = around(start, end, n, static_cast<size_t>(max_lag));
    sums.add(start, r.at(0, start, end), m.at(0, mlo, mhi));
  }
  const std::vector<long> candidates = candidate_lags(sums.correlations(), max_lag);
  if (candidates.empty()) return std::nullopt;
  const std::array<std::vector<long>, 3> lags{lags_to_check(candidates, max_lag), {}, {}};
  return pick_peak(candidates, direct_correlations(r, m, n, max_lag, block, lags)[0], max_lag);
}

namespace {

struct Plateau {
  size_t begin = 0, end = 0;  ///< grid indices [begin, end)
  double level = 0.0;
};

/// Maximal runs of at least min_len points whose range is within 2 tol, found greedily from the left as the
/// points arrive: from each start the run extends as far as it can; a long enough run is kept and the scan goes on
/// after it, else it goes on at the next point. The run's end never moves back as its start moves on, so the
/// minimum and maximum of the run are kept in monotonic queues of (index, value): O(n), and the queues hold only
/// the run's successive minima and maxima (a few points, but for a run that creeps monotonically within the tolerance).
class PlateauScan {
 public:
  PlateauScan(double tol, size_t min_len) : tol_(tol), min_len_(min_len) {}

  /// The next `count` points, k0, k0 + 1, ... (k0 the point after the last one added), values v.
  void add(size_t k0, const double* v, size_t count) {
    // The scan's state in locals: stored in the object, it would be loaded again after every point stored in a
    // queue (a Point holds a size_t, as the queues' ends are). It goes back to the object where a queue grows.
    assert(k0 == j_);
    Point *lo = lo_.at.data(), *hi = hi_.at.data();
    size_t lo_head = lo_.head, lo_tail = lo_.tail, hi_head = hi_.head, hi_tail = hi_.tail;
    size_t i = i_, j = j_;
    const double width = 2.0 * tol_;
    const auto push = [&](size_t k, double x) {
      while (lo_tail > lo_head && lo[lo_tail - 1].v >= x) --lo_tail;
      while (hi_tail > hi_head && hi[hi_tail - 1].v <= x) --hi_tail;
      if (lo_tail == lo_.at.size() || hi_tail == hi_.at.size()) {
        lo_.head = lo_head, lo_.tail = lo_tail, hi_.head = hi_head, hi_.tail = hi_tail;
        if (lo_.tail == lo_.at.size()) lo_.make_room();
        if (hi_.tail == hi_.at.size()) hi_.make_room();
        lo = lo_.at.data(), hi = hi_.at.data();
        lo_head = lo_.head, lo_tail = lo_.tail, hi_head = hi_.head, hi_tail = hi_.tail;
      }
      lo[lo_tail++] = {k, x};
      hi[hi_tail++] = {k, x};
    };
    for (size_t n = 0; n < count; ++n) {
      const size_t k = k0 + n;
      const double x = v[n];
      // A point equal to the one before it (a held command: about 40 % of them) extends the run, and takes that
      // point's place at the back of both queues: what push does, without its loops.
      if (lo_tail > lo_head && lo[lo_tail - 1].k + 1 == k && lo[lo_tail - 1].v == x) {
        lo[lo_tail - 1].k = k;
        hi[hi_tail - 1].k = k;
        j = k + 1;
        continue;
      }
      for (;;) {
        if (i == j) {  // no run: x starts one, or is skipped
          lo_head = lo_tail = hi_head = hi_tail = 0;
          if (std::isnan(x)) {
            i = k + 1;
          } else {
            push(k, x);
          }
          break;
        }
        if (!std::isnan(x) && std::max(hi[hi_head].v, x) - std::min(lo[lo_head].v, x) <= width) {
          push(k, x);  // the common case: x extends the run
          break;
        }
        if (j - i >= min_len_) {  // the run ends here, long enough: kept, and x tries again
          out_.push_back({i, j, 0.5 * (lo[lo_head].v + hi[hi_head].v)});
          i = j;
          continue;
        }
        if (lo[lo_head].k == i) ++lo_head;  // too short: its start moves on, and x tries again
        if (hi[hi_head].k == i) ++hi_head;
        ++i;
      }
      j = k + 1;
    }
    lo_.head = lo_head, lo_.tail = lo_tail, hi_.head = hi_head, hi_.tail = hi_tail;
    i_ = i, j_ = j;
  }

  std::vector<Plateau> finish() {
    if (j_ - i_ >= min_len_) out_.push_back({i_, j_, 0.5 * (lo_.front().v + hi_.front().v)});
    i_ = j_;
    return std::move(out_);
  }

 private:
  struct Point {
    size_t k;
    double v;
  };
  /// Points leave at the front or the back: [head, tail) of a buffer that is compacted or grown when full
  /// (std::deque cost as much as the whole scan).
  struct Queue {
    std::vector<Point> at;
    size_t head = 0, tail = 0;
    const Point& front() const { return at[head]; }
    void make_room() {
      if (2 * head >= tail && head > 0) {
        std::copy(at.begin() + static_cast<std::ptrdiff_t>(head), at.begin() + static_cast<std::ptrdiff_t>(tail),
                  at.begin());
        tail -= head;
        head = 0;
      } else {
        at.resize(std::max<size_t>(64, 2 * at.size()));
      }
    }
  };

  double tol_;
  size_t min_len_;
  size_t i_ = 0, j_ = 0;  // the run [i_, j_); j_ is the next point
  Queue lo_, hi_;         // increasing minima, decreasing maxima of the run
  std::vector<Plateau> out_;
};

/// One segment between two held levels, measured as the points go by: the first crossings of 10 % and 90 % of the
/// step by the command and by the measured series (90 % from the 10 % crossing on), the peak beyond the new level,
/// and the last point outside the settling band.
struct SegmentScan {
  size_t k0 = 0, k1 = 0;  ///< grid points [k0, k1): from the last point of the old level to the end of the new one
  double from = 0, to = 0, step = 0, dir = 0, lo_level = 0, hi_level = 0, band = 0;
  double c10 = kNaN, c90 = kNaN, m10 = kNaN, m90 = kNaN, peak = 0.0;
  size_t last_out = 0;
  bool ends_inside = false;

  SegmentScan(const Plateau& a, const Plateau& b, double band_width)
      : k0(a.end - 1),
        k1(b.end),
        from(a.level),
        to(b.level),
        step(b.level - a.level),
        dir(step > 0 ? 1.0 : -1.0),
        lo_level(a.level + 0.1 * step),
        hi_level(a.level + 0.9 * step),
        band(band_width),
        last_out(k0) {}

  void add(size_t k, double r, double m) {
    const auto kd = static_cast<double>(k);
    if (!std::isnan(r)) {
      if (std::isnan(c10) && (r - lo_level) * dir >= 0.0) c10 = kd;
      if (std::isnan(c90) && (r - hi_level) * dir >= 0.0) c90 = kd;
    }
    if (std::isnan(m)) return;
    if (std::isnan(m10) && (m - lo_level) * dir >= 0.0) m10 = kd;
    if (!std::isnan(m10) && std::isnan(m90) && (m - hi_level) * dir >= 0.0) m90 = kd;
    peak = std::max(peak, (m - to) * dir);
    const bool inside = std::abs(m - to) <= band;
    if (!inside) last_out = k;
    ends_inside = inside;
  }

  StepSegment result(Axis axis, double t0, double dt) const {
    StepSegment seg;
    seg.axis = axis;
    seg.t_start_s = t0 + dt * static_cast<double>(k0);
    seg.t_end_s = t0 + dt * static_cast<double>(k1 - 1);
    seg.from = from;
    seg.to = to;
    seg.cmd_rise_time_s = (c90 - c10) * dt;
    seg.rise_time_s = (m90 - m10) * dt;
    seg.overshoot = peak / std::abs(step);
    seg.settling_time_s = ends_inside ? dt * static_cast<double>(last_out + 1 - k0) : kNaN;
    return seg;
  }
};

/// The time of a series' first sample; nullopt if it is empty.
std::optional<double> first_time(const VelocitySeries& series) {
  LocalVelocitySample s;
  if (!series()(s)) return std::nullopt;
  return s.t_s;
}

/// local_velocity_from_poses as a reader: the poses within +-half of the current one wait in a deque.
class LocalVelocityReader {
 public:
  LocalVelocityReader(PoseReader read, double half) : read_(std::move(read)), half_(half) { have_next_ = read_(next_); }

  bool operator()(LocalVelocitySample& out) {
    for (;; ++i_) {
      if (i_ == first_ + window_.size()) {
        if (!have_next_) return false;
        load();
      }
      const Entry& c = window_[i_ - first_];  // (a deque keeps its elements where they are)
      const double t = c.t_s;
      while (first_ < i_ && window_.front().t_s < t - half_) {
        window_.pop_front();
        ++first_;
      }
      while (have_next_ && next_.t_s <= t + half_) load();
      const size_t n = window_.size();
      if (n < 3) continue;
      double st = 0, stt = 0;
      Vec3 sy = Vec3::Zero(), sty = Vec3::Zero();
      for (const Entry& e : window_) {
        const double dt = e.t_s - t;
        const Vec3 y(e.x, e.y, e.theta);
        st += dt;
        stt += dt * dt;
        sy += y;
        sty += dt * y;
      }
      const auto cn = static_cast<double>(n);
      const double den = stt - st * st / cn;
      if (den <= 0.0) continue;
      const Vec3 slope = (sty - st * sy / cn) / den;
      const double ct = std::cos(c.theta_raw), sn = std::sin(c.theta_raw);
      out.t_s = t;
      out.vel = Vec3(ct * slope.x() + sn * slope.y(), -sn * slope.x() + ct * slope.y(), slope.z());
      ++i_;
      return true;
    }
  }

 private:
  struct Entry {
    double t_s, x, y, theta, theta_raw;  // theta unwrapped along the whole series
  };
  void load() {
    const double theta = last_theta_ ? unwrap_angle(*last_theta_, next_.theta_rad) : next_.theta_rad;
    window_.push_back({next_.t_s, next_.pos_m.x(), next_.pos_m.y(), theta, next_.theta_rad});
    last_theta_ = theta;
    have_next_ = read_(next_);
  }

  PoseReader read_;
  double half_;
  PoseSample next_;
  bool have_next_ = false;
  std::deque<Entry> window_;  // poses first_, first_ + 1, ...
  size_t first_ = 0, i_ = 0;
  std::optional<double> last_theta_;  // the unwrapped orientation of the last pose loaded
};

}  // namespace

std::string_view to_string(Axis axis) {
  switch (axis) {
    case Axis::kForward:
      return "forward";
    case Axis::kLeft:
      return "left";
    case Axis::kAngular:
      return "angular";
  }
  return "?";
}

namespace {

template <class Sample>
std::function<std::function<bool(Sample&)>()> span_series(std::span<const Sample> samples) {
  return [samples] {
    return [samples, i = size_t{0}](Sample& out) mutable {
      if (i >= samples.size()) return false;
      out = samples[i++];
      return true;
    };
  };
}

}  // namespace

VelocitySeries series_of(std::span<const LocalVelocitySample> samples) {
  return span_series(samples);
}

PoseSeries series_of(std::span<const PoseSample> poses) {
  return span_series(poses);
}

VelocitySeries local_velocity_series(PoseSeries poses, double window_s) {
  return [poses = std::move(poses), half = 0.5 * window_s]() -> VelocityReader {
    // std::function wants a copyable callable: the reader's state is shared by its copies.
    auto reader = std::make_shared<LocalVelocityReader>(poses(), half);
    return [reader](LocalVelocitySample& out) { return (*reader)(out); };
  };
}

std::vector<LocalVelocitySample> local_velocity_from_poses(std::span<const PoseSample> poses, double window_s) {
  std::vector<LocalVelocitySample> out;
  out.reserve(poses.size());
  VelocityReader read = local_velocity_series(series_of(poses), window_s)();
  for (LocalVelocitySample s; read(s);) out.push_back(s);
  return out;
}

namespace {

/// Pass 1's sums of one axis at zero lag.
struct ZeroLag {
  double sum2 = 0, sr = 0, srr = 0, max_abs = 0;
  int64_t samples = 0;
};

/// Pass 1's sums, taking points in order: per axis, `count` points of ref and meas at once.
struct ErrorsAndLevels {
  std::array<ZeroLag, 3> zero{};
  std::array<PlateauScan, 3> levels;
  bool find_levels = true;
  std::array<bool, 3> axis_levels{true, true, true};  ///< (with find_levels) the axes whose levels are found
  size_t points = 0;
  void add(size_t a, const double* r, const double* m, size_t count) {
    if (find_levels) levels[a].add(points, r, count);
    ZeroLag z = zero[a];  // (a copy: the pointers might alias its sums, which would then live in memory)
    for (size_t i = 0; i < count; ++i) add_point(z, r[i], m[i]);
    zero[a] = z;
  }
  /// add() of the three axes, their points side by side (three independent chains of additions).
  void add_all(const std::array<const double*, 3>& r, const std::array<const double*, 3>& m, size_t count) {
    if (find_levels) {
      for (size_t a = 0; a < 3; ++a) {
        if (axis_levels[a]) levels[a].add(points, r[a], count);
      }
    }
    std::array<ZeroLag, 3> z = zero;
    for (size_t i = 0; i < count; ++i) {
      add_point(z[0], r[0][i], m[0][i]);
      add_point(z[1], r[1][i], m[1][i]);
      add_point(z[2], r[2][i], m[2][i]);
    }
    zero = z;
  }

 private:
  static void add_point(ZeroLag& z, double rk, double mk) {
    if (std::isnan(rk) || std::isnan(mk)) return;
    const double e = mk - rk;
    z.sum2 += e * e;
    z.max_abs = std::max(z.max_abs, std::abs(e));
    z.sr += rk;
    z.srr += rk * rk;
    ++z.samples;
  }
};

double scale_of(size_t a) {
  return axis_scale(static_cast<Axis>(a));
}

/// Both series held in memory: the passes compute their grid again from the samples instead of storing it.
struct HeldSeries {
  std::span<const LocalVelocitySample> reference, measured;
};

/// What track_velocity's passes share: the grid t0 + k dt (k < n) both series are put on and stored (or, of
/// series held in memory, computed again by every pass), the block layout every pass reads it in, and per axis the
/// results one pass hands to the next. track_velocity calls the passes in the order of the member functions below.
class TrackingPasses {
 public:
  TrackingPasses(const VelocityOptions& options, double t0, std::optional<HeldSeries> held = std::nullopt)
      : options_(options),
        t0_(t0),
        dt_(options.grid_dt_s),
        max_lag_(static_cast<long>(std::lround(options.max_lag_s / dt_))),
        m_lag_(static_cast<size_t>(max_lag_)),
        min_len_(std::max<size_t>(static_cast<size_t>(std::ceil(options.plateau_hold_s / dt_)), 2)),
        pass1_(fresh_pass1()),
        held_(held),
        ref_grid_(options.window_points),
        meas_grid_(options.window_points) {}

  bool put_on_grid(VelocityReader reference, VelocityReader measured);
  /// The same for held series, whose grid is not stored.
  bool put_held_on_grid();
  void zero_lag_metrics(TrackingReport& report);
  void scan_lags_and_segments();
  void refine_latency(TrackingReport& report);
  void aligned_errors(TrackingReport& report);
  void add_segments(TrackingReport& report) const;

 private:
  ErrorsAndLevels fresh_pass1() const {
    return ErrorsAndLevels{{},
                           {PlateauScan(options_.plateau_tol * scale_of(0), min_len_),
                            PlateauScan(options_.plateau_tol * scale_of(1), min_len_),
                            PlateauScan(options_.plateau_tol * scale_of(2), min_len_)},
                           options_.segments};
  }

  const VelocityOptions& options_;
  const double t0_;
  const double dt_;
  const long max_lag_;
  const size_t m_lag_;
  const size_t min_len_;
  /// A pass's windows onto the reference's and the measured series' grids (one pair at a time), for the `axes`
  /// it reads (of held series only those are computed); `held_capacity` points per axis in a regenerated window (at
  /// least a block and its margins; default capacity_).
  std::pair<std::unique_ptr<GridWindow>, std::unique_ptr<GridWindow>> windows(std::array<bool, 3> axes = {true, true,
                                                                                                          true},
                                                                              size_t held_capacity = 0) {
    if (!held_) return {ref_grid_.window(capacity_), meas_grid_.window(capacity_)};
    const size_t capacity = held_capacity > 0 ? held_capacity : capacity_;
    return {std::make_unique<RegeneratedWindow>(held_->reference, t0_, dt_, options_.max_gap_s, n_, capacity,
                                                ref_values_, axes),
            std::make_unique<RegeneratedWindow>(held_->measured, t0_, dt_, options_.max_gap_s, n_, capacity,
                                                meas_values_, axes)};
  }
  /// What the held reference's samples tell of each axis before the grid: whether they vary by at least the
  /// latency search's threshold (their standard deviation; a guess of which axes zero_lag_metrics gives a search),
  /// and whether their range allows a segment (two levels min_step apart: a level lies within the range of the
  /// grid's values, which lie within the samples' range; half of min_step leaves room for any rounding).
  struct ReferenceSurvey {
    std::array<bool, 3> varies{}, segments{};
  };
  ReferenceSurvey survey_reference() const;

  ErrorsAndLevels pass1_;
  std::optional<HeldSeries> held_;
  GridStore ref_grid_;  // (not used for held series)
  GridStore meas_grid_;
  std::array<std::vector<double>, 3> ref_values_, meas_values_;  // the regenerated windows' values
  size_t n_ = 0;                                                 ///< grid points
  size_t block_ = 0;                                             ///< reference points per block (blocks_for)
  size_t capacity_ = 0;  ///< points per window: the widest window is a block and max_lag + 2 on either side
  std::array<std::optional<LagSums>, 3> lag_sums_;  ///< axes whose reference varies enough for a latency
  /// Held series: the latency search's sums taken in pass 0 for the axes survey_reference guessed vary (the same
  /// sums, in the same order, as pass 2 takes); zero_lag_metrics keeps those of the axes that get a search.
  std::array<std::optional<LagSums>, 3> early_sums_;
  std::array<bool, 3> early_{};  ///< the axes whose sums pass 0 took (kept by zero_lag_metrics)
  std::array<std::vector<SegmentScan>, 3> segments_;
  std::array<std::vector<long>, 3> candidates_, lags_;
  std::array<std::optional<double>, 3> lag_samples_;  ///< the latency in grid points, fractional
};

// Pass 0: both series onto the grid t0 + k dt, k < n, into the stores. The grid ends at t1, the end of the
// series that ends first: known when the grid passes it (the other has a sample beyond that point).
// Pass 1 in the same loop: the errors at zero lag, the reference's spread and its held levels. It takes a point
// once kHeld points have followed it, as the formula for n can end the grid a point before the point where a
// series was seen to end (rounding); if it ever ended it before a point taken, pass 1 reads the store again.
// False when the grid is empty (the series end before t0).
bool TrackingPasses::put_on_grid(VelocityReader reference, VelocityReader measured) {
  {
    constexpr size_t kHeld = 4, kChunk = 4096;
    std::array<std::vector<double>, 3> rs, ms;  // the newest points, not yet taken by pass 1
    const auto take = [&](size_t count) {
      for (size_t a = 0; a < 3; ++a) {
        pass1_.add(a, rs[a].data(), ms[a].data(), count);
        rs[a].erase(rs[a].begin(), rs[a].begin() + static_cast<std::ptrdiff_t>(count));
        ms[a].erase(ms[a].begin(), ms[a].begin() + static_cast<std::ptrdiff_t>(count));
      }
      pass1_.points += count;
    };
    GridCursor<VelocityReader> ref(std::move(reference), t0_, dt_, options_.max_gap_s);
    GridCursor<VelocityReader> meas(std::move(measured), t0_, dt_, options_.max_gap_s);
    std::optional<size_t> grid_points;
    for (size_t k = 0; !grid_points || k < *grid_points; ++k) {  // (ends: every series ends)
      const Vec3 r = ref.next(), m = meas.next();
      if (!grid_points && (ref.last_time() || meas.last_time())) {
        constexpr double kInf = std::numeric_limits<double>::infinity();
        const double t1 = std::min(ref.last_time().value_or(kInf), meas.last_time().value_or(kInf));
        if (t1 <= t0_) return false;
        grid_points = static_cast<size_t>(std::floor((t1 - t0_) / dt_)) + 1;
        if (k >= *grid_points) break;
      }
      ref_grid_.push(r);
      meas_grid_.push(m);
      for (size_t a = 0; a < 3; ++a) {
        rs[a].push_back(r(static_cast<Eigen::Index>(a)));
        ms[a].push_back(m(static_cast<Eigen::Index>(a)));
      }
      if (rs[0].size() == kChunk + kHeld) take(kChunk);
    }
    ref_grid_.truncate(*grid_points);
    meas_grid_.truncate(*grid_points);
    if (pass1_.points <= *grid_points) take(std::min(rs[0].size(), *grid_points - pass1_.points));
  }
  n_ = ref_grid_.size();
  block_ = blocks_for(n_, max_lag_).block;
  capacity_ = std::max(options_.window_points, block_ + 2 * m_lag_ + 8);
  if (pass1_.points != n_) {
    pass1_ = fresh_pass1();
    const auto [ref, meas] = windows();
    for (size_t start = 0; start < n_; start += block_) {
      const size_t end = std::min(n_, start + block_);
      for (size_t a = 0; a < 3; ++a) pass1_.add(a, ref->at(a, start, end), meas->at(a, start, end), end - start);
      pass1_.points = end;
    }
  }
  return true;
}

// Pass 0 of held series: the grid ends at the end of the series that ends first (where put_on_grid finds it: the
// first grid point after a series' last sample), so its points are known before; pass 1 takes them as they come.
bool TrackingPasses::put_held_on_grid() {
  const double t1 = std::min(held_->reference.back().t_s, held_->measured.back().t_s);
  if (t1 <= t0_) return false;
  n_ = static_cast<size_t>(std::floor((t1 - t0_) / dt_)) + 1;
  block_ = blocks_for(n_, max_lag_).block;
  // A window computed again holds a few blocks: it stays in the cache, and moving its margins costs little.
  capacity_ = 4 * (block_ + 2 * m_lag_ + 8);
  const ReferenceSurvey survey = survey_reference();
  pass1_.axis_levels = survey.segments;
  const std::array<bool, 3>& guess = survey.varies;
  if (guess[0] || guess[1] || guess[2]) {
    // In the blocks of the latency search, so that the guessed axes' sums are taken here, not in pass 2.
    for (size_t a = 0; a < 3; ++a) {
      if (guess[a]) early_sums_[a].emplace(n_, max_lag_);
    }
    const auto [ref, meas] = windows();
    for (size_t start = 0; start < n_; start += block_) {
      const size_t end = std::min(n_, start + block_);
      const auto [mlo, mhi] = around(start, end, n_, m_lag_);
      std::array<const double*, 3> r{}, m{}, m_block{};
      for (size_t a = 0; a < 3; ++a) {
        r[a] = ref->at(a, start, end);
        m[a] = meas->at(a, mlo, mhi);
        m_block[a] = m[a] + (start - mlo);
      }
      pass1_.add_all(r, m_block, end - start);
      pass1_.points = end;
      for (size_t a = 0; a < 3; ++a) {
        if (early_sums_[a]) early_sums_[a]->add(start, r[a], m[a]);
      }
    }
    return true;
  }
  constexpr size_t kChunk = 4096;
  GridCursor<SpanReader> ref(SpanReader{held_->reference}, t0_, dt_, options_.max_gap_s);
  GridCursor<SpanReader> meas(SpanReader{held_->measured}, t0_, dt_, options_.max_gap_s);
  std::array<std::vector<double>, 3> rs, ms;
  for (auto* v : {&rs, &ms}) {
    for (auto& axis : *v) axis.resize(kChunk);
  }
  for (size_t k = 0; k < n_; k += kChunk) {
    const size_t count = std::min(kChunk, n_ - k);
    ref.fill(count, rs[0].data(), rs[1].data(), rs[2].data());
    meas.fill(count, ms[0].data(), ms[1].data(), ms[2].data());
    pass1_.add_all({rs[0].data(), rs[1].data(), rs[2].data()}, {ms[0].data(), ms[1].data(), ms[2].data()}, count);
    pass1_.points += count;
  }
  return true;
}

TrackingPasses::ReferenceSurvey TrackingPasses::survey_reference() const {
  ReferenceSurvey out;
  const std::span<const LocalVelocitySample> r = held_->reference;
  const auto count = static_cast<double>(r.size());
  Vec3 sum = Vec3::Zero(), sum_sq = Vec3::Zero();
  Vec3 lo = r.front().vel, hi = r.front().vel;
  for (const LocalVelocitySample& x : r) {
    sum += x.vel;
    sum_sq += x.vel.cwiseProduct(x.vel);
    lo = lo.cwiseMin(x.vel);
    hi = hi.cwiseMax(x.vel);
  }
  for (size_t a = 0; a < 3; ++a) {
    const auto i = static_cast<Eigen::Index>(a);
    const double mean = sum(i) / count;
    out.varies[a] = std::sqrt(std::max(0.0, sum_sq(i) / count - mean * mean)) >= options_.min_variation * scale_of(a);
    // (not a number anywhere: levels found as before)
    out.segments[a] = !(hi(i) - lo(i) < 0.5 * options_.min_step * scale_of(a)) || !std::isfinite(sum(i));
  }
  return out;
}

// The metrics at zero lag from pass 1's sums; which axes get a latency search, and the segments between held
// command levels.
void TrackingPasses::zero_lag_metrics(TrackingReport& report) {
  for (size_t a = 0; a < 3; ++a) {
    AxisMetrics& m = report.axes[a];
    const ZeroLag& z = pass1_.zero[a];
    m.max_abs_error = z.max_abs;
    m.samples = z.samples;
    const std::vector<Plateau> plateaus =
        options_.segments && pass1_.axis_levels[a] ? pass1_.levels[a].finish() : std::vector<Plateau>();
    if (m.samples == 0) continue;
    const auto c = static_cast<double>(m.samples);
    m.rmse = std::sqrt(z.sum2 / c);
    const double ref_sigma = std::sqrt(std::max(0.0, z.srr / c - (z.sr / c) * (z.sr / c)));
    m.latency_s = kNaN;
    m.peak_correlation = kNaN;
    m.rmse_aligned = m.rmse;
    if (ref_sigma >= options_.min_variation * scale_of(a)) {
      if (early_sums_[a]) {
        early_[a] = true;  // (taken in pass 0)
      } else {
        lag_sums_[a].emplace(n_, max_lag_);
      }
    }
    // Segments between held command levels.
    for (size_t p = 0; p + 1 < plateaus.size(); ++p) {
      const double step = plateaus[p + 1].level - plateaus[p].level;
      if (std::abs(step) < options_.min_step * scale_of(a)) continue;
      const double band = std::max(options_.settle_fraction * std::abs(step), options_.settle_min * scale_of(a));
      segments_[a].emplace_back(plateaus[p], plateaus[p + 1], band);
    }
  }
}

// Pass 2: the frequency-domain sums of the latency search (those pass 0 did not take); the segments (in order of
// k0, overlapping by at most one point: active ones are [first, next)). Then the lags the direct correlations must
// decide.
void TrackingPasses::scan_lags_and_segments() {
  const bool sums = std::any_of(lag_sums_.begin(), lag_sums_.end(), [](const auto& l) { return l.has_value(); });
  const bool segments = std::any_of(segments_.begin(), segments_.end(), [](const auto& s) { return !s.empty(); });
  if (sums || segments) {
    // Only segments: a block where none lies is not read (a regenerated window then holds one block).
    std::array<bool, 3> axes{};
    for (size_t a = 0; a < 3; ++a) axes[a] = lag_sums_[a].has_value() || !segments_[a].empty();
    const auto [ref, meas] = windows(axes, sums ? 0 : block_ + 8);
    std::array<size_t, 3> first{}, next{};
    for (size_t start = 0; start < n_; start += block_) {
      const size_t end = std::min(n_, start + block_);
      const auto [mlo, mhi] = sums ? around(start, end, n_, m_lag_) : std::pair{start, end};
      for (size_t a = 0; a < 3; ++a) {
        std::vector<SegmentScan>& segs = segments_[a];
        // (segments are in order of k0: none from first on reaches into a block that they start after)
        if (!lag_sums_[a] && (first[a] == segs.size() || segs[first[a]].k0 >= end)) continue;
        const double* r = ref->at(a, start, end);
        const double* m = meas->at(a, mlo, mhi);
        if (lag_sums_[a]) lag_sums_[a]->add(start, r, m);
        for (size_t k = start; k < end && first[a] < segs.size(); ++k) {
          while (next[a] < segs.size() && segs[next[a]].k0 == k) ++next[a];
          for (size_t s = first[a]; s < next[a]; ++s) segs[s].add(k, r[k - start], m[k - mlo]);
          while (first[a] < next[a] && segs[first[a]].k1 <= k + 1) ++first[a];
        }
      }
    }
  }
  for (size_t a = 0; a < 3; ++a) {
    std::optional<LagSums>& taken = early_[a] ? early_sums_[a] : lag_sums_[a];
    if (!taken) continue;
    candidates_[a] = candidate_lags(taken->correlations(), max_lag_);
    taken.reset();
    lags_[a] = lags_to_check(candidates_[a], max_lag_);
  }
  for (auto& e : early_sums_) e.reset();
}

// Pass 3: the direct correlations of the lags that decide each peak, with parabolic refinement through the peak
// and its neighbours.
void TrackingPasses::refine_latency(TrackingReport& report) {
  if (std::none_of(lags_.begin(), lags_.end(), [](const auto& l) { return !l.empty(); })) return;
  const auto [ref, meas] = windows({!lags_[0].empty(), !lags_[1].empty(), !lags_[2].empty()});
  const auto exact = direct_correlations(*ref, *meas, n_, max_lag_, block_, lags_);
  for (size_t a = 0; a < 3; ++a) {
    if (lags_[a].empty()) continue;
    const auto peak = pick_peak(candidates_[a], exact[a], max_lag_);
    if (!peak) continue;
    // A peak at a bound of the search is no measurement: the correlation may still rise beyond it.
    if (std::abs(peak->lag) >= max_lag_) {
      report.axes[a].latency_at_bound = true;
      continue;
    }
    double frac = 0.0;
    const double y0 = peak->before, y1 = peak->at, y2 = peak->after;
    const double den = y0 - 2.0 * y1 + y2;
    if (!std::isnan(y0) && !std::isnan(y2) && den < 0.0) frac = std::clamp(0.5 * (y0 - y2) / den, -0.5, 0.5);
    lag_samples_[a] = static_cast<double>(peak->lag) + frac;
    report.axes[a].latency_s = *lag_samples_[a] * dt_;
    report.axes[a].peak_correlation = peak->at;
  }
}

// Pass 4: the error with the reference delayed by the (fractional) latency: ref(t - lag) against meas(t).
void TrackingPasses::aligned_errors(TrackingReport& report) {
  if (std::none_of(lag_samples_.begin(), lag_samples_.end(), [](const auto& l) { return l.has_value(); })) return;
  const auto [ref, meas] =
      windows({lag_samples_[0].has_value(), lag_samples_[1].has_value(), lag_samples_[2].has_value()});
  std::array<double, 3> sum{};
  std::array<long, 3> count{};
  const long ln = static_cast<long>(n_);
  for (size_t start = 0; start < n_; start += block_) {
    const size_t end = std::min(n_, start + block_);
    const auto [rlo, rhi] = around(start, end, n_, m_lag_ + 2);
    for (size_t a = 0; a < 3; ++a) {
      if (!lag_samples_[a]) continue;
      const long whole = static_cast<long>(std::floor(*lag_samples_[a]));
      const double frac = *lag_samples_[a] - static_cast<double>(whole);
      const double* r = ref->at(a, rlo, rhi);
      const double* m = meas->at(a, start, end);
      double sum_a = sum[a];
      long count_a = count[a];
      for (size_t k = start; k < end; ++k) {
        const long i0 = static_cast<long>(k) - whole - 1, i1 = static_cast<long>(k) - whole;
        if (i0 < 0 || i1 >= ln) continue;
        const double r0 = r[static_cast<size_t>(i0) - rlo], r1 = r[static_cast<size_t>(i1) - rlo];
        const double mk = m[k - start];
        if (std::isnan(r0) || std::isnan(r1) || std::isnan(mk)) continue;
        const double rv = r1 + frac * (r0 - r1);
        sum_a += (mk - rv) * (mk - rv);
        ++count_a;
      }
      sum[a] = sum_a;
      count[a] = count_a;
    }
  }
  for (size_t a = 0; a < 3; ++a) {
    if (lag_samples_[a])
      report.axes[a].rmse_aligned = count[a] > 0 ? std::sqrt(sum[a] / static_cast<double>(count[a])) : kNaN;
  }
}

// The segments of all axes, by start time.
void TrackingPasses::add_segments(TrackingReport& report) const {
  for (size_t a = 0; a < 3; ++a) {
    for (const SegmentScan& s : segments_[a]) report.segments.push_back(s.result(static_cast<Axis>(a), t0_, dt_));
  }
  std::sort(report.segments.begin(), report.segments.end(),
            [](const StepSegment& x, const StepSegment& y) { return x.t_start_s < y.t_start_s; });
}

}  // namespace

namespace {

/// The passes of track_velocity in order, once pass 0 has put the series on the grid.
TrackingReport finish_passes(TrackingPasses& passes) {
  TrackingReport report;
  passes.zero_lag_metrics(report);
  passes.scan_lags_and_segments();
  passes.refine_latency(report);
  passes.aligned_errors(report);
  passes.add_segments(report);
  return report;
}

}  // namespace

TrackingReport track_velocity(const VelocitySeries& reference, const VelocitySeries& measured,
                              const VelocityOptions& options) {
  const auto ref_first = first_time(reference), meas_first = first_time(measured);
  if (!ref_first || !meas_first) return {};
  TrackingPasses passes(options, std::max(*ref_first, *meas_first));
  if (!passes.put_on_grid(reference(), measured())) return {};
  return finish_passes(passes);
}

TrackingReport track_velocity(std::span<const LocalVelocitySample> reference,
                              std::span<const LocalVelocitySample> measured, const VelocityOptions& options) {
  if (reference.empty() || measured.empty()) return {};
  TrackingPasses passes(options, std::max(reference.front().t_s, measured.front().t_s),
                        HeldSeries{reference, measured});
  if (!passes.put_held_on_grid()) return {};
  return finish_passes(passes);
}

}  // namespace kickscope::analysis
