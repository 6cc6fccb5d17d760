#pragma once
// A counting global allocator for tests that show a function allocates nothing. It replaces
// every form of the global operator new and delete (plain, array, nothrow, aligned), so that
// each allocation is counted and freed by its own kind, whatever runtime (a sanitizer's) would
// otherwise provide the forms left out; include it from exactly one source file of a test
// program.

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

/// Heap allocations made so far by this program.
inline std::atomic<long> g_allocations{0};

// GCC sees the replaced operator new's malloc meet its operator delete's free once both are
// inlined and warns of a mismatch that is not one (they are the replacements of each other).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
namespace counting_allocator_detail {
/// A counted block of `size` bytes aligned to `alignment` (0: malloc's), or nullptr.
inline void* allocate(std::size_t size, std::size_t alignment) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  if (alignment == 0) return std::malloc(size);
  return std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
}
inline void* allocate_or_throw(std::size_t size, std::size_t alignment) {
  if (void* p = allocate(size, alignment)) return p;
  throw std::bad_alloc();
}
}  // namespace counting_allocator_detail

void* operator new(std::size_t size) {
  return counting_allocator_detail::allocate_or_throw(size, 0);
}
void* operator new[](std::size_t size) {
  return counting_allocator_detail::allocate_or_throw(size, 0);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return counting_allocator_detail::allocate(size, 0);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return counting_allocator_detail::allocate(size, 0);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  return counting_allocator_detail::allocate_or_throw(size, static_cast<std::size_t>(alignment));
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return counting_allocator_detail::allocate_or_throw(size, static_cast<std::size_t>(alignment));
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return counting_allocator_detail::allocate(size, static_cast<std::size_t>(alignment));
}
void* operator new[](std::size_t size, std::align_val_t alignment,
                     const std::nothrow_t&) noexcept {
  return counting_allocator_detail::allocate(size, static_cast<std::size_t>(alignment));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
