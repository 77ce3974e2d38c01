// The replaced global allocation functions of irbl_alloc_count (see alloc_count.hpp).
#include "irbl/hal/alloc_count.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace {

// Constant-initialised thread_locals: touching them from operator new needs no TLS init call.
thread_local std::uint64_t t_count = 0;
thread_local std::uint64_t t_bytes = 0;
thread_local bool t_rt = false;
std::atomic<std::uint64_t> g_rt_count{0};

void note(std::size_t n) noexcept {
  ++t_count;
  t_bytes += n;
  if (t_rt) g_rt_count.fetch_add(1, std::memory_order_relaxed);
}

void* allocate(std::size_t n) {
  note(n);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}

void* allocate_aligned(std::size_t n, std::align_val_t al) {
  note(n);
  const auto a = static_cast<std::size_t>(al);
  const std::size_t rounded = ((n == 0 ? 1 : n) + a - 1) / a * a;  // aligned_alloc wants a multiple
  if (void* p = std::aligned_alloc(a, rounded)) return p;
  throw std::bad_alloc();
}

void* allocate_nothrow(std::size_t n) noexcept {
  note(n);
  return std::malloc(n == 0 ? 1 : n);
}

}  // namespace

namespace irbl::hal::alloc {

std::uint64_t thread_allocations() noexcept { return t_count; }
std::uint64_t thread_bytes() noexcept { return t_bytes; }
void mark_rt_thread() noexcept { t_rt = true; }
void unmark_rt_thread() noexcept { t_rt = false; }
std::uint64_t rt_allocations() noexcept { return g_rt_count.load(std::memory_order_relaxed); }

}  // namespace irbl::hal::alloc

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return allocate_nothrow(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return allocate_nothrow(n); }
void* operator new(std::size_t n, std::align_val_t al) { return allocate_aligned(n, al); }
void* operator new[](std::size_t n, std::align_val_t al) { return allocate_aligned(n, al); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
