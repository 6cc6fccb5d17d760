#pragma once
// A counting global allocator for tests that show a function allocates nothing. It replaces
// the global operator new and delete, so include it from exactly one source file of a test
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
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
