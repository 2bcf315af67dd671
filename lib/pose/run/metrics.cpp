#include "pose/run/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pose::run {

void Window::add(double value) {
  if (samples_.size() < capacity_) {
    samples_.push_back(value);
  } else {
    samples_[next_] = value;
    next_ = (next_ + 1) % capacity_;
  }
  sum_ += value;
  ++count_;
}

double Window::quantile(double q) const {
  if (samples_.empty()) return 0.0;
  std::vector<double> sorted = samples_;
  std::sort(sorted.begin(), sorted.end());
  // Nearest rank: the smallest sample with at least q of the samples at or below it.
  const double rank = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size()));
  const size_t index = rank < 1.0 ? 0 : static_cast<size_t>(rank) - 1;
  return sorted[std::min(index, sorted.size() - 1)];
}

double Window::mean() const {
  if (samples_.empty()) return 0.0;
  double total = 0.0;
  for (double v : samples_) total += v;
  return total / static_cast<double>(samples_.size());
}

const char *state_name(CameraState s) {
  switch (s) {
    case CameraState::Starting:
      return "starting";
    case CameraState::Online:
      return "online";
    case CameraState::Reconnecting:
      return "reconnecting";
    case CameraState::Offline:
      return "offline";
    case CameraState::Ended:
      return "ended";
  }
  return "?";
}

std::string escape_label(const std::string &value) {
  std::string out;
  for (char ch : value) {
    if (ch == '\\')
      out += "\\\\";
    else if (ch == '"')
      out += "\\\"";
    else if (ch == '\n')
      out += "\\n";
    else
      out += ch;
  }
  return out;
}

namespace {

// Prometheus' float form: integers without a fraction, others with enough digits.
std::string number(double v) {
  if (std::isnan(v)) return "NaN";
  char buf[64];
  if (v == std::floor(v) && std::fabs(v) < 1e15)
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

void header(std::string *out, const char *name, const char *type, const char *help) {
  *out += std::string("# HELP ") + name + " " + help + "\n";
  *out += std::string("# TYPE ") + name + " " + type + "\n";
}

template <typename F>
void family(std::string *out, const std::vector<CameraHealth> &cameras, const char *name,
            const char *type, const char *help, F value) {
  header(out, name, type, help);
  for (const CameraHealth &c : cameras)
    *out +=
        std::string(name) + "{camera=\"" + escape_label(c.name) + "\"} " + number(value(c)) + "\n";
}

void summary(std::string *out, const std::vector<CameraHealth> &cameras, const char *name,
             const char *help, const Window CameraHealth::*window) {
  header(out, name, "summary", help);
  for (const CameraHealth &c : cameras) {
    const Window &w = c.*window;
    const std::string label = "camera=\"" + escape_label(c.name) + "\"";
    for (const char *q : {"0.5", "0.95"})
      *out += std::string(name) + "{" + label + ",quantile=\"" + q + "\"} " +
              number(w.size() ? w.quantile(std::atof(q)) : NAN) + "\n";
    *out += std::string(name) + "_sum{" + label + "} " + number(w.sum()) + "\n";
    *out += std::string(name) + "_count{" + label + "} " + number(static_cast<double>(w.count())) +
            "\n";
  }
}

}  // namespace

std::string render_prometheus(const std::vector<CameraHealth> &cameras) {
  std::string out;
  family(&out, cameras, "gst_pose_frames_in_total", "counter",
         "Decoded frames that entered the camera's processing.",
         [](const CameraHealth &c) { return static_cast<double>(c.frames_in); });
  family(&out, cameras, "gst_pose_frames_processed_total", "counter",
         "Frames whose people were written to every output of the camera.",
         [](const CameraHealth &c) { return static_cast<double>(c.frames_processed); });
  family(&out, cameras, "gst_pose_frames_dropped_total", "counter",
         "Source frames dropped before the outputs (the network was busy).",
         [](const CameraHealth &c) { return static_cast<double>(c.frames_dropped); });
  family(&out, cameras, "gst_pose_reconnects_total", "counter",
         "Times the camera was torn down and rebuilt after a failure.",
         [](const CameraHealth &c) { return static_cast<double>(c.reconnects); });
  family(&out, cameras, "gst_pose_camera_online", "gauge",
         "1 while the camera delivers frames, else 0.",
         [](const CameraHealth &c) { return c.state == CameraState::Online ? 1.0 : 0.0; });
  family(&out, cameras, "gst_pose_last_frame_age_seconds", "gauge",
         "Seconds since the camera's last processed frame (NaN before the first).",
         [](const CameraHealth &c) { return c.last_frame_age_s < 0 ? NAN : c.last_frame_age_s; });
  family(&out, cameras, "gst_pose_people_per_frame", "gauge",
         "Mean number of people over the camera's recent processed frames.",
         [](const CameraHealth &c) { return c.people_per_frame.mean(); });
  summary(&out, cameras, "gst_pose_inference_seconds",
          "Network time per processed frame (preprocess and forward).", &CameraHealth::inference_s);
  summary(&out, cameras, "gst_pose_latency_seconds",
          "From the decoded frame to its message being published.", &CameraHealth::latency_s);
  return out;
}

std::string render_table(const std::vector<CameraHealth> &cameras) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-12s %-12s %6s %8s %8s %8s %11s %11s %6s %5s %7s\n", "camera",
                "state", "fps", "in", "done", "dropped", "infer ms", "latency ms", "people",
                "recon", "age s");
  out += line;
  for (const CameraHealth &c : cameras) {
    char infer[32], lat[32], age[16];
    std::snprintf(infer, sizeof infer, "%.0f/%.0f", c.inference_s.quantile(0.5) * 1e3,
                  c.inference_s.quantile(0.95) * 1e3);
    std::snprintf(lat, sizeof lat, "%.0f/%.0f", c.latency_s.quantile(0.5) * 1e3,
                  c.latency_s.quantile(0.95) * 1e3);
    if (c.last_frame_age_s < 0)
      std::snprintf(age, sizeof age, "-");
    else
      std::snprintf(age, sizeof age, "%.1f", c.last_frame_age_s);
    std::snprintf(line, sizeof line,
                  "%-12s %-12s %6.1f %8llu %8llu %8llu %11s %11s %6.1f %5llu %7s\n", c.name.c_str(),
                  state_name(c.state), c.fps, static_cast<unsigned long long>(c.frames_in),
                  static_cast<unsigned long long>(c.frames_processed),
                  static_cast<unsigned long long>(c.frames_dropped), infer, lat,
                  c.people_per_frame.mean(), static_cast<unsigned long long>(c.reconnects), age);
    out += line;
  }
  return out;
}

}  // namespace pose::run
