#pragma once
// Counts heap allocations made by RT threads after init, for the flight binary's timing report.
// The flight binary replaces the global operator new (rt_alloc_counter.cpp); a thread marked with
// mark_rt_thread() adds every allocation it makes to one atomic counter.
#include <cstdint>

namespace irbl::app {

void mark_rt_thread();
/// The lockstep executive runs the groups on the main thread: it marks it only while they run.
void unmark_rt_thread();
std::uint64_t rt_allocations();

}  // namespace irbl::app
