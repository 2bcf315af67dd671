// Health of each camera: counters, recent timings and their quantiles, and the
// two ways they are shown: Prometheus' text exposition format (served at
// /metrics) and a one-line-per-camera table for a person watching. Plain C++;
// the tool feeds it from pad probes and reads it from its main loop.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pose::run {

// The last `capacity` samples of one timing, for quantiles over recent frames
// (a summary over a sliding window, as Prometheus client libraries keep).
class Window {
 public:
  explicit Window(size_t capacity = 512) : capacity_(capacity) {}
  void add(double value);
  // Nearest-rank quantile of the samples in the window (q in [0, 1]); 0 when empty.
  double quantile(double q) const;
  size_t size() const { return samples_.size(); }
  double mean() const;  // of the samples in the window; 0 when empty
  // Over every sample ever added, for Prometheus' _sum and _count.
  double sum() const { return sum_; }
  uint64_t count() const { return count_; }

 private:
  size_t capacity_;
  std::vector<double> samples_;  // a ring once full
  size_t next_ = 0;
  double sum_ = 0.0;
  uint64_t count_ = 0;
};

enum class CameraState { Starting, Online, Reconnecting, Offline, Ended };
const char *state_name(CameraState s);  // "starting", "online", ...

// One camera's health, as shown; the tool keeps one per camera under a lock.
struct CameraHealth {
  std::string name;
  CameraState state = CameraState::Starting;
  std::string reason;              // why it is in that state ("" when online)
  uint64_t frames_in = 0;          // decoded frames that entered processing
  uint64_t frames_processed = 0;   // messages written (every output had the frame)
  uint64_t frames_dropped = 0;     // source frames that never reached the outputs
  uint64_t reconnects = 0;         // rebuilds after a failure
  uint64_t people = 0;             // people summed over processed frames
  double last_frame_age_s = -1.0;  // since the last processed frame; < 0: none yet
  Window inference_s;              // network time per processed frame
  Window latency_s;                // from decoded to published
  Window people_per_frame{64};
  // Processed frames per second over the last table interval (the tool sets it).
  double fps = 0.0;
};

// Prometheus text format 0.0.4: HELP and TYPE lines, then one sample per camera
// (label camera="<name>") for: gst_pose_frames_in_total,
// gst_pose_frames_processed_total, gst_pose_frames_dropped_total,
// gst_pose_reconnects_total (counters), gst_pose_camera_online (1/0),
// gst_pose_last_frame_age_seconds, gst_pose_people_per_frame (gauges), and
// the summaries gst_pose_inference_seconds and gst_pose_latency_seconds
// (quantile="0.5" and "0.95", _sum, _count).
std::string render_prometheus(const std::vector<CameraHealth> &cameras);

// A label value escaped as the text format asks (\\, \", \n).
std::string escape_label(const std::string &value);

// The table a person watches: a header line and one line per camera with its
// state, fps, counters, p50/p95 of inference and latency in ms, people per
// frame and reconnects.
std::string render_table(const std::vector<CameraHealth> &cameras);

}  // namespace pose::run
