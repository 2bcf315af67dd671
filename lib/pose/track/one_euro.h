// The One Euro filter (Casiez, Roussel and Vogel, "1 Euro Filter: A Simple
// Speed-based Low-pass Filter for Noisy Input in Interactive Systems", CHI
// 2012): a first-order low-pass filter whose cutoff rises with the signal's
// speed, so a still keypoint is smoothed hard (little jitter) and a moving one
// lightly (little lag). Written from the paper's equations. Plain C++.
#pragma once

namespace pose::track {

// cutoff = min_cutoff + beta * |speed|, speed low-passed at derivative_cutoff.
// Frequencies in Hz. The speed is measured in `speed_unit`s per second (the
// tracker passes the person's size, so beta is per person size per second
// and the same values fit near and far people and any frame size).
struct OneEuroParams {
  float min_cutoff = 1.0f;
  float beta = 0.0f;
  float derivative_cutoff = 1.0f;
};

// One filtered 2D point.
class OneEuroFilter2d {
 public:
  // Filters (x, y) sampled at time t (seconds, increasing). The first call,
  // and any call after reset(), returns the input. A time step <= 0 (a
  // repeated timestamp) returns the last output unchanged.
  void filter(float *x, float *y, double t, const OneEuroParams &params, float speed_unit = 1.f);
  void reset() { initialised_ = false; }
  bool initialised() const { return initialised_; }

 private:
  bool initialised_ = false;
  double t_prev_ = 0;
  float x_prev_ = 0, y_prev_ = 0;    // last outputs
  float dx_prev_ = 0, dy_prev_ = 0;  // last filtered derivatives
};

// The smoothing factor of a first-order low-pass filter with cutoff
// frequency `cutoff` (Hz) for a time step dt (s): 1 / (1 + tau / dt),
// tau = 1 / (2 pi cutoff).
float one_euro_alpha(float cutoff, double dt);

}  // namespace pose::track
