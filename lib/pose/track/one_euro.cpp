#include "pose/track/one_euro.h"

#include <cmath>

namespace pose::track {

float one_euro_alpha(float cutoff, double dt) {
  const double tau = 1.0 / (2.0 * M_PI * static_cast<double>(cutoff));
  return static_cast<float>(1.0 / (1.0 + tau / dt));
}

void OneEuroFilter2d::filter(float *x, float *y, double t, const OneEuroParams &params,
                             float speed_unit) {
  if (!initialised_) {
    initialised_ = true;
    t_prev_ = t;
    x_prev_ = *x;
    y_prev_ = *y;
    dx_prev_ = dy_prev_ = 0.f;
    return;
  }
  const double dt = t - t_prev_;
  if (!(dt > 0)) {
    *x = x_prev_;
    *y = y_prev_;
    return;
  }
  // The derivative is low-passed at a fixed cutoff; its magnitude (the 2D
  // speed, so the filter treats every direction alike) sets the cutoff.
  const float a_d = one_euro_alpha(params.derivative_cutoff, dt);
  const float dx = static_cast<float>((*x - x_prev_) / dt);
  const float dy = static_cast<float>((*y - y_prev_) / dt);
  dx_prev_ += a_d * (dx - dx_prev_);
  dy_prev_ += a_d * (dy - dy_prev_);
  const float speed = std::hypot(dx_prev_, dy_prev_) / (speed_unit > 0 ? speed_unit : 1.f);
  const float a = one_euro_alpha(params.min_cutoff + params.beta * speed, dt);
  x_prev_ += a * (*x - x_prev_);
  y_prev_ += a * (*y - y_prev_);
  t_prev_ = t;
  *x = x_prev_;
  *y = y_prev_;
}

}  // namespace pose::track
