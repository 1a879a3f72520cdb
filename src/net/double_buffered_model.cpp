#include "listereo/net/double_buffered_model.h"

#include <chrono>
#include <thread>

namespace listereo::net {

DoubleBufferedModel::DoubleBufferedModel(const LiStereoNet& model, const InferenceLayout& layout) : layout_(layout) {
  copies_[0] = inferenceCopy(model, layout_);
  copies_[1] = inferenceCopy(model, layout_);
}

DoubleBufferedModel::Lease::~Lease() {
  if (owner_) owner_->users_[slot_].fetch_sub(1);
}

LiStereoNet& DoubleBufferedModel::Lease::model() const { return owner_->copies_[slot_]; }

std::uint64_t DoubleBufferedModel::Lease::version() const { return owner_->versions_[slot_]; }

DoubleBufferedModel::Lease DoubleBufferedModel::acquire() {
  for (;;) {
    const int slot = front_.load();
    users_[slot].fetch_add(1);
    // A swap between the load and the count may have handed `slot` to a publisher: take the new front.
    if (front_.load() == slot) return Lease(this, slot);
    users_[slot].fetch_sub(1);
  }
}

void DoubleBufferedModel::publish(const LiStereoNet& weights) {
  std::lock_guard<std::mutex> lock(publish_);
  const int back = 1 - front_.load();
  LiStereoNet next = inferenceCopy(weights, layout_);  // built before the wait: frames end meanwhile
  // Frames begun before the previous swap: a frame takes tens of ms or more, so sleep rather than spin.
  while (users_[back].load() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  copies_[back] = next;
  versions_[back] = version_.load() + 1;
  version_.fetch_add(1);
  front_.store(back);
}

}  // namespace listereo::net
