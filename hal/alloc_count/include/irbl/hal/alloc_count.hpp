#pragma once
// Heap allocation counting for the flight binary and the tests. Linking irbl_alloc_count replaces
// the global operator new/delete ([replacement.functions]); every operator new call is counted for
// the calling thread, and, while the thread is marked RT, also in one process-wide RT counter.
//   - irbl-flight marks its RT threads (mark_rt_thread) and reports rt_allocations() after init;
//   - tests wrap a region in a ThreadScope (irbl::test::AllocGuard) and expect zero allocations.
// The replacements forward to malloc/aligned_alloc, so ASan still sees every block.
#include <cstdint>

namespace irbl::hal::alloc {

/// operator new calls made by the calling thread since it started.
[[nodiscard]] std::uint64_t thread_allocations() noexcept;
/// Bytes those calls requested.
[[nodiscard]] std::uint64_t thread_bytes() noexcept;

/// From now on the calling thread's allocations also count in rt_allocations().
void mark_rt_thread() noexcept;
/// Stops that (the lockstep executive runs the groups on the main thread only while marked).
void unmark_rt_thread() noexcept;
/// operator new calls made by marked threads while marked, over the whole process.
[[nodiscard]] std::uint64_t rt_allocations() noexcept;

/// The calling thread's allocations while this scope lives (scopes nest; other threads' are not
/// counted). Only for the thread that made it.
class ThreadScope {
 public:
  ThreadScope() noexcept : start_count_(thread_allocations()), start_bytes_(thread_bytes()) {}
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;
  ~ThreadScope() = default;
  /// operator new calls by this thread since the scope was made.
  [[nodiscard]] std::uint64_t allocations() const noexcept { return thread_allocations() - start_count_; }
  /// Bytes requested by those calls.
  [[nodiscard]] std::uint64_t bytes() const noexcept { return thread_bytes() - start_bytes_; }

 private:
  std::uint64_t start_count_;
  std::uint64_t start_bytes_;
};

}  // namespace irbl::hal::alloc
