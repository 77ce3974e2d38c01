#pragma once
// The flight module's rate groups and their tasks, in one table (PX4's work-queue table is the
// model): period, SCHED_FIFO priority, execution budget, and the order of the tasks. The flight
// binary's config defaults, both executives, the multi-robot simulator and the ROS lockstep runner
// read it; nothing else states a rate.
//
// Order: groups and tasks are listed in data-flow order (a producer before its consumers). The
// lockstep executive runs the tasks due at one instant in this order, so a LiDAR frame reaches the
// cell, the reference and the motors in the same tick; the RT executive runs the groups
// concurrently, one thread each, by priority.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace irbl::rates {

enum class GroupId : std::uint8_t { kMap = 0, kCell, kPosition, kAttitude };
inline constexpr std::size_t kGroupCount = 4;

struct GroupEntry {
  GroupId id;
  std::string_view name;
  std::int64_t period_ns;
  int priority;  ///< SCHED_FIFO priority where permitted (higher runs first)
};

struct TaskEntry {
  std::string_view name;
  GroupId group;
  std::uint32_t divider;  ///< runs every divider-th cycle of its group
  std::int64_t budget_ns;  ///< execution-time budget of one run
};

inline constexpr std::array<GroupEntry, kGroupCount> kGroups{{
    {GroupId::kMap, "map", 100'000'000, 50},          // 10 Hz: one LiDAR frame, map, markers, A*
    {GroupId::kCell, "cell", 50'000'000, 60},         // 20 Hz: B, W, centroid, rules (sec. III)
    {GroupId::kPosition, "position", 10'000'000, 70}, // 100 Hz: MPC (sec. IV)
    {GroupId::kAttitude, "attitude", 2'500'000, 80},  // 400 Hz: estimator, SE(3), mixer, failsafe
}};

inline constexpr std::array<TaskEntry, 5> kTasks{{
    {"map", GroupId::kMap, 1, 50'000'000},
    {"planner", GroupId::kMap, 5, 200'000'000},  // 2 Hz A*, in the map thread (both touch the maps)
    {"cell", GroupId::kCell, 1, 25'000'000},
    {"position", GroupId::kPosition, 1, 3'000'000},
    {"attitude", GroupId::kAttitude, 1, 1'000'000},
}};

constexpr const GroupEntry& group(GroupId id) { return kGroups[static_cast<std::size_t>(id)]; }

constexpr const TaskEntry& task_entry(std::string_view name) {
  for (const TaskEntry& t : kTasks) {
    if (t.name == name) return t;
  }
  return kTasks[0];  // unreachable for the names above; a constant expression fails to compile otherwise
}

/// A task's own period (its group's period times its divider).
constexpr std::int64_t task_period_ns(std::string_view name) {
  const TaskEntry& t = task_entry(name);
  return group(t.group).period_ns * t.divider;
}

/// The group budget: the sum of its tasks' budgets.
constexpr std::int64_t group_budget_ns(GroupId id) {
  std::int64_t sum = 0;
  for (const TaskEntry& t : kTasks) sum += t.group == id ? t.budget_ns : 0;
  return sum;
}

/// How many periods of the fastest group (the attitude group: the simulators' tick) fit into a
/// task's period.
constexpr std::int64_t ticks_per(std::string_view task) {
  return task_period_ns(task) / group(GroupId::kAttitude).period_ns;
}

static_assert(kGroups[0].id == GroupId::kMap && kGroups[1].id == GroupId::kCell &&
                  kGroups[2].id == GroupId::kPosition && kGroups[3].id == GroupId::kAttitude,
              "kGroups is indexed by GroupId");
static_assert(ticks_per("map") * group(GroupId::kAttitude).period_ns == task_period_ns("map") &&
                  ticks_per("cell") * group(GroupId::kAttitude).period_ns == task_period_ns("cell") &&
                  ticks_per("position") * group(GroupId::kAttitude).period_ns ==
                      task_period_ns("position"),
              "every period is a whole number of attitude ticks");

}  // namespace irbl::rates
