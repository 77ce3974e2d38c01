#include "irbl/hal/livox/frame_assembler.hpp"

namespace irbl::hal::livox {

namespace {
constexpr std::int64_t kBackwardResetNs = 1'000'000'000;  // a sensor reboot / time-sync step

std::int64_t floor_to(std::int64_t t, std::int64_t w) {
  const std::int64_t q = t / w;
  return (t % w != 0 && t < 0 ? q - 1 : q) * w;
}
}  // namespace

FrameAssembler::FrameAssembler(std::int64_t window_ns, DeskewHook* deskew)
    : window_ns_(window_ns > 0 ? window_ns : 100'000'000), deskew_(deskew) {
  for (hal::LidarFrame& f : frames_) (void)free_.try_push(&f);  // before any thread runs
}

void FrameAssembler::open_window(std::int64_t start) {
  open_ = true;
  start_ = start;
  cur_ = nullptr;
  if (free_.try_pop(cur_) != ContainerStatus::kOk) {
    cur_ = nullptr;
    ++counters_.frames_no_buffer;
    return;
  }
  cur_->stamp_ns = start;
  cur_->count = 0;
  cur_->dropped = 0;
}

void FrameAssembler::publish() {
  if (cur_ != nullptr) {
    if (deskew_ != nullptr) deskew_->deskew(*cur_);
    cur_->stamp_ns += offset_ns_;
    // The queue holds as many slots as the pool has frames, so this push cannot fail.
    (void)ready_.try_push(cur_);
    ++counters_.frames_published;
  }
  cur_ = nullptr;
  open_ = false;
}

void FrameAssembler::add_points(std::span<const Point> pts) {
  for (const Point& p : pts) {
    if (skip_no_return_ && p.x == 0.0f && p.y == 0.0f && p.z == 0.0f) {
      ++counters_.points_no_return;
      continue;
    }
    if (!open_) {
      open_window(floor_to(p.t_ns, window_ns_));
    } else if (p.t_ns >= start_ + window_ns_) {
      publish();
      open_window(floor_to(p.t_ns, window_ns_));
    } else if (p.t_ns < start_) {
      if (p.t_ns < start_ - kBackwardResetNs) {
        ++counters_.time_resets;
        publish();
        open_window(floor_to(p.t_ns, window_ns_));
      } else {
        ++counters_.points_late;
        continue;
      }
    }
    if (cur_ == nullptr) {
      ++counters_.points_no_buffer;
      continue;
    }
    if (cur_->count >= cap::kMaxScanPoints) {
      ++cur_->dropped;
      ++counters_.points_frame_full;
      continue;
    }
    hal::LidarPoint& q = cur_->points[cur_->count++];
    q.x = p.x;
    q.y = p.y;
    q.z = p.z;
    q.reflectivity = p.reflectivity;
    q.tag = p.tag;
    q.reserved = 0;
    q.dt_ns = static_cast<std::int32_t>(p.t_ns - start_);
  }
}

void FrameAssembler::add_packet(const ParsedPacket& pkt) {
  if (pkt.is_imu()) {
    add_imu(pkt.imu);
  } else {
    add_points(std::span<const Point>(pkt.points.data(), pkt.count));
  }
}

void FrameAssembler::add_imu(const ImuRecord& imu) {
  if (deskew_ != nullptr) deskew_->on_imu(imu);
}

void FrameAssembler::flush() {
  if (open_) publish();
}

bool FrameAssembler::check_time(std::int64_t sensor_ns, std::int64_t arrival_ns) {
  const SensorTime t = clock_.observe(sensor_ns, arrival_ns);
  if (t == SensorTime::kSuspect) {
    ++counters_.packets_time_suspect;
    return false;
  }
  if (t == SensorTime::kStepped) {
    flush();  // the open window is in the old sensor time: publish it as it is
    ++counters_.time_steps;
    counters_.last_time_step_ns = clock_.last_step_ns();
  }
  offset_ns_ = clock_.offset_ns();
  return true;
}

const hal::LidarFrame* FrameAssembler::acquire_frame() {
  hal::LidarFrame* newest = nullptr;
  hal::LidarFrame* f = nullptr;
  while (ready_.try_pop(f) == ContainerStatus::kOk) {
    if (newest != nullptr) {
      (void)free_.try_push(newest);
      ++counters_.frames_superseded;
    }
    newest = f;
  }
  return newest;
}

const hal::LidarFrame* FrameAssembler::acquire_next_frame() {
  hal::LidarFrame* f = nullptr;
  return ready_.try_pop(f) == ContainerStatus::kOk ? f : nullptr;
}

void FrameAssembler::release_frame(const hal::LidarFrame* frame) {
  for (hal::LidarFrame& f : frames_) {
    if (&f == frame) {
      (void)free_.try_push(&f);
      return;
    }
  }
}

}  // namespace irbl::hal::livox
