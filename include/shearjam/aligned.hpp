#pragma once
// Arrays that start at a cache line (64 B). std::allocator's large blocks start 16 B past a
// page, so every 64-byte vector load of a per-particle array straddled two lines, and the line
// at each boundary between two threads' chunks of kParticleChunk particles held both threads'
// particles. Aligned, a chunk starts at a line: +4% for disks on one thread and +8-10% on two
// at N = 16384 (docs/performance.md, session 21). The same bits: only addresses change.
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace shearjam {

template <class T> struct LineAllocator {
  using value_type = T;
  static constexpr std::align_val_t kLine{64};
  LineAllocator() noexcept = default;
  template <class U> LineAllocator(const LineAllocator<U>&) noexcept {} // NOLINT: rebinding
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kLine)); }
  void deallocate(T* p, std::size_t n) noexcept { ::operator delete(p, n * sizeof(T), kLine); }
  template <class U> bool operator==(const LineAllocator<U>&) const noexcept { return true; }
};

// A std::vector whose data() is 64-byte aligned.
template <class T> using LineVector = std::vector<T, LineAllocator<T>>;
using Doubles = LineVector<double>;
using Indices = LineVector<std::int32_t>;

} // namespace shearjam
