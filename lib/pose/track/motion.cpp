#include "pose/track/motion.h"

#include <algorithm>

namespace pose::track {

void KeypointMotion::init(float x, float y, float vx, float vy, double t,
                          const MotionNoise &noise) {
  initialised_ = true;
  t_ = t;
  state_ << x, y, vx, vy;
  measured_ << x, y;
  covariance_.setZero();
  covariance_(0, 0) = noise.measurement * noise.measurement;
  covariance_(1, 1) = noise.initial_velocity * noise.initial_velocity;
}

void KeypointMotion::update(float x, float y, double t, const MotionNoise &noise) {
  const float dt = static_cast<float>(std::max(0.0, t - t_));
  if (dt > 0) {
    // Predict: F = [1 dt; 0 1], Q = q [dt^4/4 dt^3/2; dt^3/2 dt^2].
    Eigen::Matrix2f f;
    f << 1.f, dt, 0.f, 1.f;
    state_ = f * state_;
    const float q = noise.acceleration * noise.acceleration;
    Eigen::Matrix2f process;
    process << dt * dt * dt * dt / 4.f, dt * dt * dt / 2.f, dt * dt * dt / 2.f, dt * dt;
    covariance_ = f * covariance_ * f.transpose() + q * process;
    t_ = t;
  }
  // Update with H = [1 0]: the gain is the first column of P over S.
  const float s = covariance_(0, 0) + noise.measurement * noise.measurement;
  const Eigen::Vector2f gain = covariance_.col(0) / s;
  const Eigen::RowVector2f innovation(x - state_(0, 0), y - state_(0, 1));
  state_ += gain * innovation;
  measured_ << x, y;
  const Eigen::Matrix2f p = covariance_;
  covariance_ = p - gain * p.row(0);
}

Eigen::Vector2f KeypointMotion::predict(double t, double max_extrapolation) const {
  const double dt = std::clamp(t - t_, 0.0, std::max(0.0, max_extrapolation));
  return measured_ + static_cast<float>(dt) * velocity();
}

float KeypointMotion::predict_variance(double t, double max_extrapolation,
                                       const MotionNoise &noise) const {
  const float dt = static_cast<float>(std::clamp(t - t_, 0.0, std::max(0.0, max_extrapolation)));
  const float q = noise.acceleration * noise.acceleration;
  return covariance_(0, 0) + 2.f * dt * covariance_(0, 1) + dt * dt * covariance_(1, 1) +
         q * dt * dt * dt * dt / 4.f;
}

}  // namespace pose::track
