#include "ofnav/world/obstacle_future.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ofnav {

ObstacleFuture::ObstacleFuture(std::vector<std::unique_ptr<ObstacleMotion>> motions, double dt)
    : motions_(std::move(motions)), dt_(dt) {
  if (!(std::isfinite(dt) && dt > 0.0)) {
    throw std::invalid_argument("ObstacleFuture: dt must be positive, got " + std::to_string(dt));
  }
  for (const auto& m : motions_) {
    if (!m) throw std::invalid_argument("ObstacleFuture: null obstacle motion");
    states_.push_back(m->state());
  }
}

void ObstacleFuture::extendTo(int last_step) {
  if (last_step <= stepped_) return;
  states_.reserve(static_cast<std::size_t>(last_step + 1) * motions_.size());
  while (stepped_ < last_step) {
    // As the episode steps them, minus the robot: these obstacles do not see it.
    for (auto& m : motions_) m->step(dt_);
    for (const auto& m : motions_) states_.push_back(m->state());
    ++stepped_;
  }
}

std::span<const ObstacleState> ObstacleFuture::at(int step) const {
  if (step < 0 || step > stepped_) {
    throw std::out_of_range("ObstacleFuture::at(" + std::to_string(step) + "): known up to step " +
                            std::to_string(stepped_));
  }
  const std::size_t n = motions_.size();
  return {states_.data() + static_cast<std::size_t>(step) * n, n};
}

}  // namespace ofnav
