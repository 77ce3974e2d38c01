#include "irbl/hal/ros/sensor_queues.hpp"

namespace irbl::hal::rosbridge {

QueuedLidar::QueuedLidar() : frames_(std::make_unique<LidarFrame[]>(kSlots)) { state_.fill(Slot::kFree); }

LidarFrame* QueuedLidar::begin_write() {
  for (std::size_t i = 0; i < kSlots; ++i) {
    if (state_[i] == Slot::kFree) {
      state_[i] = Slot::kWriting;
      return &frames_[i];
    }
  }
  ++frames_dropped_;
  return nullptr;
}

void QueuedLidar::commit(LidarFrame* f) {
  const auto i = static_cast<std::size_t>(f - frames_.get());
  if (i >= kSlots || state_[i] != Slot::kWriting) return;
  state_[i] = Slot::kReady;
  seq_[i] = next_seq_++;
  ++committed_;
  last_frame_ns_ = f->stamp_ns;
}

void QueuedLidar::abort(LidarFrame* f) {
  const auto i = static_cast<std::size_t>(f - frames_.get());
  if (i < kSlots && state_[i] == Slot::kWriting) state_[i] = Slot::kFree;
}

const LidarFrame* QueuedLidar::acquire_frame() {
  std::size_t best = kSlots;
  for (std::size_t i = 0; i < kSlots; ++i) {
    if (state_[i] == Slot::kReady && (best == kSlots || seq_[i] > seq_[best])) best = i;
  }
  if (best == kSlots) return nullptr;
  for (std::size_t i = 0; i < kSlots; ++i) {
    if (i != best && state_[i] == Slot::kReady) {  // superseded before anyone read it
      state_[i] = Slot::kFree;
      ++frames_stale_;
    }
  }
  state_[best] = Slot::kAcquired;
  return &frames_[best];
}

void QueuedLidar::release_frame(const LidarFrame* f) {
  const auto i = static_cast<std::size_t>(f - frames_.get());
  if (i < kSlots && state_[i] == Slot::kAcquired) state_[i] = Slot::kFree;
}

void QueuedImu::push(const ImuSample& s) {
  ring_.push_overwrite(s);
  last_ns_ = s.stamp_ns;
}
bool QueuedImu::poll(ImuSample& out) { return ring_.pop(out) == ContainerStatus::kOk; }

void QueuedOdometry::push(const OdometrySample& s) {
  ring_.push_overwrite(s);
  last_ns_ = s.stamp_ns;
}
bool QueuedOdometry::poll(OdometrySample& out) { return ring_.pop(out) == ContainerStatus::kOk; }

}  // namespace irbl::hal::rosbridge
