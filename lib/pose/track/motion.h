// Constant-velocity motion of one keypoint: a Kalman filter with state
// (position, velocity) per axis and the "white noise acceleration" model.
//
// Why a Kalman filter rather than a plain velocity estimate (last two
// positions): the network's keypoints jitter by a few pixels, so a two-point
// velocity is mostly noise and the prediction of a skipped frame would
// amplify it; the filter weighs each measurement by the uncertainty it has
// accumulated, handles any time step (timestamps come from the buffers, and a
// lost track may come back after many frames) and a keypoint missing on some
// frames (its uncertainty grows, so the first new measurement counts fully).
// x and y share the same model and measurement times, so they share one 2x2
// covariance: two states, one covariance, all fixed-size Eigen (cheap enough
// for every keypoint of every person on every frame).
#pragma once

#include <Eigen/Core>

namespace pose::track {

struct MotionNoise {
  // Standard deviation of a keypoint measurement, in pixels.
  float measurement = 2.f;
  // Standard deviation of the acceleration, in pixels / s^2.
  float acceleration = 200.f;
  // Standard deviation of the velocity of a new keypoint, in pixels / s.
  float initial_velocity = 200.f;
};

class KeypointMotion {
 public:
  // Starts at (x, y) at time t with velocity (vx, vy).
  void init(float x, float y, float vx, float vy, double t, const MotionNoise &noise);
  // Advances to time t (no-op if t is not later) and folds in the
  // measurement (x, y).
  void update(float x, float y, double t, const MotionNoise &noise);
  // Position at time t: the last measurement moved by the filtered velocity,
  // for at most `max_extrapolation` seconds past it (so a lost keypoint does
  // not fly away). From the measurement, not the filtered position, because
  // on the shared video that measured closer to the network's next pose
  // (docs/TRACKING.md): people move little between frames, and the filtered
  // position lags.
  Eigen::Vector2f predict(double t, double max_extrapolation) const;
  // The variance (pixels^2, per axis) of that position, process noise
  // included: how far the keypoint may be from the prediction.
  float predict_variance(double t, double max_extrapolation, const MotionNoise &noise) const;
  Eigen::Vector2f position() const { return state_.row(0).transpose(); }
  Eigen::Vector2f velocity() const { return state_.row(1).transpose(); }
  double time() const { return t_; }
  bool initialised() const { return initialised_; }

 private:
  bool initialised_ = false;
  double t_ = 0;
  // Row 0: position (x, y); row 1: velocity (vx, vy).
  Eigen::Matrix2f state_ = Eigen::Matrix2f::Zero();
  Eigen::Matrix2f covariance_ = Eigen::Matrix2f::Zero();
  Eigen::Vector2f measured_ = Eigen::Vector2f::Zero();  // the last measurement
};

}  // namespace pose::track
