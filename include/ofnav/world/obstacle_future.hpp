// The true future of the dynamic obstacles of one episode, for evaluation only (the clairvoyant
// `oracle` controller, control/oracle.hpp).
//
// For obstacles that do not react to the robot (ObstacleReaction::None) the future depends only
// on the run seed: a second copy of the episode's obstacles, drawn from the same run seed and
// stepped with no robot in the world, moves exactly as the episode's own do, random streams
// included. The copy is stepped lazily, as far as it is asked, so an episode that ends early
// costs only what it used. Reacting obstacles' futures depend on the robot; whoever builds an
// ObstacleFuture must refuse them (eval::runScenarioEpisode does).
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "ofnav/world/dynamic_obstacles.hpp"

namespace ofnav {

class ObstacleFuture {
 public:
  /// `motions` in the episode's order, at time 0; `dt` is the episode's step. Throws
  /// std::invalid_argument for a non-positive dt.
  ObstacleFuture(std::vector<std::unique_ptr<ObstacleMotion>> motions, double dt);

  /// Steps the copy until the states up to time last_step * dt are known. Not thread-safe (one
  /// future per episode).
  void extendTo(int last_step);
  /// The last step known.
  int known() const { return stepped_; }
  /// The obstacles' true states at time step * dt, 0 <= step <= known(), in the episode's
  /// order; valid until the next extendTo(). Throws std::out_of_range outside that.
  std::span<const ObstacleState> at(int step) const;

  std::size_t size() const { return motions_.size(); }
  double dt() const { return dt_; }

 private:
  std::vector<std::unique_ptr<ObstacleMotion>> motions_;
  double dt_;
  std::vector<ObstacleState> states_;  ///< [step * size() + i], steps 0 .. stepped_
  int stepped_ = 0;
};

}  // namespace ofnav
