// gst-pose-run: many cameras in one process, each rebuilt on its own when it
// drops, with health per camera (docs/USAGE.md, "Cameras").
//
//   gst-pose-run [--config FILE] [--json-dir DIR] [--mqtt URL] [--metrics-port N] [URI...]
//
// The logic (configuration checks, backoff, metrics and their text forms) is
// lib/pose/run/; this file is the glue: one GStreamer pipeline per camera,
// a bus watch each, pad probes that count frames and time them, a GLib main
// loop that rebuilds cameras, serves /metrics (libsoup 3), re-streams over
// RTSP (gst-rtsp-server) and publishes each camera's state (libmosquitto).
#include <glib-unix.h>
#include <glib/gstdio.h>
#include <gst/gst.h>
#include <gst/pose/pose_meta.h>
#include <gst/rtsp-server/rtsp-server.h>
#include <libsoup/soup.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "pose/net/model_presets.h"
#include "pose/io/mqtt_publisher.h"
#include "pose/run/backoff.h"
#include "pose/run/camera_config.h"
#include "pose/run/metrics.h"

namespace {

using pose::run::CameraConfig;
using pose::run::CameraHealth;
using pose::run::CameraState;

struct Options {
  std::string config_file;
  std::string json_dir;
  std::string mqtt;  // mqtt://[user[:password]@]host[:port]
  int metrics_port = -1;
  int rtsp_port = 8554;
  double table_interval_s = 5.0;
  double eos_timeout_s = 30.0;
  std::string host_name;  // for MQTT client ids
};

struct Runner;

struct Camera {
  CameraConfig cfg;
  Runner *runner = nullptr;
  std::unique_ptr<pose::run::Backoff> backoff;

  // Main thread only.
  GstElement *pipeline = nullptr;
  GstElement *paf = nullptr;  // for inference-time
  guint bus_watch = 0;
  guint retry_source = 0;
  int build = 0;          // incremented per pipeline built
  bool finished = false;  // no more pipelines: ended, failed or stopped
  bool failed = false;
  gint64 built_us = 0;
  std::unique_ptr<pose::mqtt::Publisher> status;
  std::string open_segment;   // the MP4 segment splitmuxsink is writing, "" if none
  std::string record_prefix;  // this build's segment names start with it

  // Shared with the streaming threads.
  std::mutex lock;
  CameraHealth health;
  guint64 next_source_frame = 0;         // the runner's frame counter, across rebuilds
  std::map<guint64, gint64> entered_us;  // source frame -> when it was decoded
  bool have_previous = false;            // at the outputs, in this build
  guint64 previous_frame = 0;
  gint64 last_frame_us = 0;           // monotonic, last frame decoded (0: none in this build)
  gint64 last_done_us = 0;            // monotonic, last frame processed
  std::atomic<int> online_build{-1};  // build whose first frame was announced
  uint64_t processed_at_last_table = 0;
};

struct Runner {
  Options opts;
  std::vector<std::unique_ptr<Camera>> cameras;
  GMainLoop *loop = nullptr;
  bool stopping = false;
  int signals = 0;
  int exit_status = 0;
  SoupServer *metrics = nullptr;
  GstRTSPServer *rtsp = nullptr;
  gint64 last_table_us = 0;
};

std::string now_iso() {
  GDateTime *t = g_date_time_new_now_utc();
  gchar *s = g_date_time_format(t, "%Y-%m-%dT%H:%M:%S");
  char ms[8];
  g_snprintf(ms, sizeof ms, ".%03dZ", g_date_time_get_microsecond(t) / 1000);
  std::string out = std::string(s) + ms;
  g_free(s);
  g_date_time_unref(t);
  return out;
}

std::string json_string(const std::string &s) {
  gchar *escaped = g_strescape(s.c_str(), nullptr);
  std::string out = std::string("\"") + escaped + "\"";
  g_free(escaped);
  return out;
}

std::string status_topic(const Camera &cam) { return "gst-pose/" + cam.cfg.name + "/status"; }

std::string status_payload(const std::string &camera, const char *state, const std::string &reason,
                           uint64_t reconnects) {
  return "{\"schema\":\"gst-pose-status/1\",\"camera\":" + json_string(camera) + ",\"state\":\"" +
         state + "\",\"reason\":" + json_string(reason) +
         ",\"reconnects\":" + std::to_string(reconnects) + ",\"timestamp\":\"" + now_iso() + "\"}";
}

// Logged and published (retained) on every change of state.
void set_state(Camera *cam, CameraState state, const std::string &reason) {
  uint64_t reconnects;
  {
    std::lock_guard<std::mutex> guard(cam->lock);
    cam->health.state = state;
    cam->health.reason = reason;
    reconnects = cam->health.reconnects;
  }
  g_printerr("gst-pose-run: %s: %s%s%s\n", cam->cfg.name.c_str(), pose::run::state_name(state),
             reason.empty() ? "" : ": ", reason.c_str());
  if (cam->status)
    cam->status->publish(
        status_topic(*cam),
        status_payload(cam->cfg.name, pose::run::state_name(state), reason, reconnects));
}

// --- the camera's pipeline ----------------------------------------------------

std::string quoted(const std::string &s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

bool is_model_file(const std::string &model) {
  return model.find('/') != std::string::npos || model.find('.') != std::string::npos;
}

std::string describe_pipeline(Camera &cam, const Options &opts, bool have_instance) {
  const CameraConfig &c = cam.cfg;
  // Only the video is linked (a camera's audio pad stays unlinked, which
  // decodebin accepts while another stream is linked).
  std::string d = "uridecodebin name=src uri=" + quoted(c.uri) + " src. ! video/x-raw ";
  // A live camera never waits: while the network is busy its older frames are
  // dropped (and counted), so latency stays bounded. A file waits.
  d += c.live ? "! queue name=entry leaky=downstream max-size-buffers=1 max-size-bytes=0 "
                "max-size-time=0 "
              : "! queue name=entry max-size-buffers=4 max-size-bytes=0 max-size-time=0 ";
  d += "! videoconvert ! posepaf name=paf ";
  d += is_model_file(c.model) ? "model-file=" + quoted(c.model) : "model=" + c.model;
  d += " inference-interval=" + std::to_string(c.inference_interval);
  // One network per model for all the cameras that use it (posepaf instance).
  if (have_instance) d += " instance=" + quoted("gst-pose-run:" + c.model);
  d += " ! poseparse ";
  if (c.tracking) d += "! posetrack ";
  const std::string common = " source=" + quoted(c.name) + " source-frames=true ";
  if (!c.json_file.empty())
    d += "! posemeta name=json append=true location=" + quoted(c.json_file) + common;
  if (!c.mqtt_topic.empty() && !opts.mqtt.empty()) {
    std::string topic = c.mqtt_topic;
    for (size_t at; (at = topic.find("{camera}")) != std::string::npos;)
      topic.replace(at, 8, c.name);
    d += "! posemeta name=mqtt location=" + quoted(opts.mqtt + "/" + topic) +
         " max-queued=" + std::to_string(c.max_queued) + common;
  }
  const bool branches = !c.record_dir.empty() || c.restream;
  if (branches && c.overlay) d += "! poseoverlay ";
  if (!branches) return d + "! fakesink name=end sync=false async=false";
  d += "! tee name=t t. ! queue ! fakesink name=end sync=false async=false ";
  if (!c.record_dir.empty()) {
    GDateTime *t = g_date_time_new_now_local();
    gchar *stamp = g_date_time_format(t, "%Y%m%d-%H%M%S");
    g_date_time_unref(t);
    // One name per build: a camera rebuilt after a drop never overwrites a segment.
    cam.record_prefix =
        c.record_dir + "/" + c.name + "-" + stamp + "-" + std::to_string(cam.build) + "-";
    const std::string pattern = cam.record_prefix + "%05d.mp4";
    g_free(stamp);
    d += "t. ! queue name=recordq leaky=downstream max-size-buffers=16 max-size-bytes=0 "
         "max-size-time=0 ! "
         "videoconvert ! x264enc tune=zerolatency speed-preset=superfast key-int-max=50 ! "
         "h264parse ! splitmuxsink name=record muxer-factory=mp4mux send-keyframe-requests=true "
         "location=" +
         quoted(pattern) +
         " max-size-time=" + std::to_string(static_cast<guint64>(c.segment_seconds) * GST_SECOND) +
         " ";
  }
  if (c.restream)
    d += "t. ! queue leaky=downstream max-size-buffers=2 max-size-bytes=0 max-size-time=0 ! "
         "intervideosink channel=" +
         quoted("gst-pose-run-" + c.name) + " ";
  return d;
}

// Entering processing (after decoding, before the leaky queue): numbered with
// the camera's own counter (the buffer offset, which posemeta's source-frames
// writes) and timed.
GstPadProbeReturn on_frame_entered(GstPad *, GstPadProbeInfo *info, gpointer data) {
  auto *cam = static_cast<Camera *>(data);
  GstBuffer *buf = gst_pad_probe_info_get_buffer(info);
  if (!buf) return GST_PAD_PROBE_OK;
  buf = gst_buffer_make_writable(buf);
  GST_PAD_PROBE_INFO_DATA(info) = buf;
  const gint64 now = g_get_monotonic_time();
  bool first;
  int build;
  {
    std::lock_guard<std::mutex> guard(cam->lock);
    GST_BUFFER_OFFSET(buf) = cam->next_source_frame;
    GST_BUFFER_OFFSET_END(buf) = GST_BUFFER_OFFSET_NONE;
    cam->entered_us[cam->next_source_frame] = now;
    // Frames dropped on the way never come out: keep the map bounded.
    while (cam->entered_us.size() > 512) cam->entered_us.erase(cam->entered_us.begin());
    ++cam->next_source_frame;
    ++cam->health.frames_in;
    first = cam->last_frame_us == 0;
    cam->last_frame_us = now;
    build = cam->build;
  }
  if (first && cam->online_build.exchange(build) != build) {
    // The state change is published from the main thread.
    struct Online {
      Camera *cam;
      int build;
    };
    g_main_context_invoke_full(
        nullptr, G_PRIORITY_DEFAULT,
        +[](gpointer p) -> gboolean {
          auto *o = static_cast<Online *>(p);
          if (o->cam->build == o->build && o->cam->pipeline && !o->cam->runner->stopping) {
            o->cam->backoff->reset();
            set_state(o->cam, CameraState::Online, "");
          }
          return G_SOURCE_REMOVE;
        },
        new Online{cam, build}, +[](gpointer p) { delete static_cast<Online *>(p); });
  }
  return GST_PAD_PROBE_OK;
}

// At the end: every output has the frame.
GstPadProbeReturn on_frame_done(GstPad *, GstPadProbeInfo *info, gpointer data) {
  auto *cam = static_cast<Camera *>(data);
  GstBuffer *buf = gst_pad_probe_info_get_buffer(info);
  if (!buf || !GST_BUFFER_OFFSET_IS_VALID(buf)) return GST_PAD_PROBE_OK;
  const gint64 now = g_get_monotonic_time();
  const guint64 frame = GST_BUFFER_OFFSET(buf);
  GstPoseMeta *meta = gst_buffer_get_pose_meta(buf);
  const guint people = meta ? gst_pose_meta_get_n_people(meta) : 0;
  gdouble inference_ms = 0.0;
  if (cam->paf) g_object_get(cam->paf, "inference-time", &inference_ms, nullptr);
  std::lock_guard<std::mutex> guard(cam->lock);
  CameraHealth &h = cam->health;
  ++h.frames_processed;
  // The same count as the messages' "dropped" (posemeta source-frames).
  if (cam->have_previous && frame > cam->previous_frame)
    h.frames_dropped += frame - cam->previous_frame - 1;
  cam->have_previous = true;
  cam->previous_frame = frame;
  auto it = cam->entered_us.find(frame);
  if (it != cam->entered_us.end()) {
    h.latency_s.add(static_cast<double>(now - it->second) / 1e6);
    cam->entered_us.erase(cam->entered_us.begin(), std::next(it));
  }
  h.inference_s.add(inference_ms / 1e3);
  h.people += people;
  h.people_per_frame.add(people);
  cam->last_done_us = now;
  return GST_PAD_PROBE_OK;
}

void add_probe(GstElement *pipeline, const char *element, const char *pad, GstPadProbeCallback cb,
               Camera *cam) {
  GstElement *e = gst_bin_get_by_name(GST_BIN(pipeline), element);
  if (!e) return;
  GstPad *p = gst_element_get_static_pad(e, pad);
  gst_pad_add_probe(p, GST_PAD_PROBE_TYPE_BUFFER, cb, cam, nullptr);
  gst_object_unref(p);
  gst_object_unref(e);
}

void on_source_setup(GstElement *, GstElement *source, gpointer) {
  // rtspsrc: a short jitter buffer (a camera's frames are wanted now), and a
  // quick TEARDOWN when the camera is rebuilt.
  GObjectClass *klass = G_OBJECT_GET_CLASS(source);
  if (g_object_class_find_property(klass, "latency"))
    g_object_set(source, "latency", 200u, nullptr);
  if (g_object_class_find_property(klass, "drop-on-latency"))
    g_object_set(source, "drop-on-latency", TRUE, nullptr);
  if (g_object_class_find_property(klass, "teardown-timeout"))
    g_object_set(source, "teardown-timeout", static_cast<guint64>(GST_SECOND / 2), nullptr);
}

gboolean on_bus(GstBus *, GstMessage *msg, gpointer data);
void start_camera(Camera *cam);

void teardown(Camera *cam) {
  if (cam->bus_watch) {
    g_source_remove(cam->bus_watch);
    cam->bus_watch = 0;
  }
  if (cam->pipeline) {
    gst_element_set_state(cam->pipeline, GST_STATE_NULL);
    gst_object_unref(cam->pipeline);
    cam->pipeline = nullptr;
    bool had_frames;
    {
      std::lock_guard<std::mutex> guard(cam->lock);
      had_frames = cam->last_frame_us != 0;
    }
    // A build that never had a frame (the camera did not answer) leaves an
    // empty segment that no player opens: it goes.
    if (!had_frames && !cam->record_prefix.empty()) {
      const std::string dir = cam->cfg.record_dir;
      if (GDir *d = g_dir_open(dir.c_str(), 0, nullptr)) {
        const std::string base = cam->record_prefix.substr(dir.size() + 1);
        while (const gchar *name = g_dir_read_name(d))
          if (g_str_has_prefix(name, base.c_str())) g_remove((dir + "/" + name).c_str());
        g_dir_close(d);
      }
    }
  }
  if (cam->paf) {
    gst_object_unref(cam->paf);
    cam->paf = nullptr;
  }
}

// A camera that fails mid-recording: end-of-stream into the recording branch
// (its own thread still runs), so that the segment being written is
// finalised and plays, then wait a little for splitmuxsink to close it.
void finish_recording(Camera *cam) {
  if (!cam->pipeline || cam->cfg.record_dir.empty()) return;
  {
    std::lock_guard<std::mutex> guard(cam->lock);
    if (cam->last_frame_us == 0) return;  // nothing was recorded in this build
  }
  GstElement *queue = gst_bin_get_by_name(GST_BIN(cam->pipeline), "recordq");
  if (!queue) return;
  GstPad *pad = gst_element_get_static_pad(queue, "sink");
  gst_pad_send_event(pad, gst_event_new_eos());
  gst_object_unref(pad);
  gst_object_unref(queue);
  GstBus *bus = gst_element_get_bus(cam->pipeline);
  gint64 deadline = g_get_monotonic_time() + 5 * G_USEC_PER_SEC;
  // Done when the segment open now is closed (on_bus follows what opened),
  // and no next one opened just after (a split under way when the EOS came).
  bool closed = false;
  for (gint64 now; (now = g_get_monotonic_time()) < deadline;) {
    GstMessage *msg =
        gst_bus_timed_pop_filtered(bus, (deadline - now) * GST_USECOND, GST_MESSAGE_ELEMENT);
    if (!msg) break;
    const GstStructure *s = gst_message_get_structure(msg);
    const gchar *location = s ? gst_structure_get_string(s, "location") : nullptr;
    if (location && gst_structure_has_name(s, "splitmuxsink-fragment-opened")) {
      cam->open_segment = location;
      if (closed) deadline = g_get_monotonic_time() + 5 * G_USEC_PER_SEC;
      closed = false;
    } else if (location && gst_structure_has_name(s, "splitmuxsink-fragment-closed") &&
               (cam->open_segment.empty() || cam->open_segment == location)) {
      closed = true;
      deadline = std::min(deadline, g_get_monotonic_time() + G_USEC_PER_SEC / 2);
    }
    gst_message_unref(msg);
  }
  cam->open_segment.clear();
  gst_object_unref(bus);
  g_printerr("gst-pose-run: %s: recording %s\n", cam->cfg.name.c_str(),
             closed ? "segment finalised" : "segment not finalised within 5 s");
}

void check_all_finished(Runner *r) {
  for (auto &c : r->cameras)
    if (!c->finished) return;
  g_main_loop_quit(r->loop);
}

void finish(Camera *cam, CameraState state, const std::string &reason, bool failed) {
  if (failed) finish_recording(cam);
  teardown(cam);
  cam->finished = true;
  cam->failed = failed;
  set_state(cam, state, reason);
  check_all_finished(cam->runner);
}

gboolean retry_camera(gpointer data) {
  auto *cam = static_cast<Camera *>(data);
  cam->retry_source = 0;
  if (!cam->runner->stopping) start_camera(cam);
  return G_SOURCE_REMOVE;
}

// The camera alone is torn down and tried again after its backoff.
void reconnect(Camera *cam, const std::string &reason) {
  finish_recording(cam);
  teardown(cam);
  set_state(cam, CameraState::Offline, reason);
  const double delay = cam->backoff->next();
  {
    std::lock_guard<std::mutex> guard(cam->lock);
    ++cam->health.reconnects;
  }
  char retry[96];
  g_snprintf(retry, sizeof retry, "retrying in %.1f s (attempt %d)", delay,
             cam->backoff->attempts());
  set_state(cam, CameraState::Reconnecting, retry);
  cam->retry_source = g_timeout_add(static_cast<guint>(delay * 1000), retry_camera, cam);
}

void start_camera(Camera *cam) {
  Runner *r = cam->runner;
  ++cam->build;
  GstElementFactory *paf_factory = gst_element_factory_find("posepaf");
  bool have_instance = false;
  if (paf_factory) {
    GstElement *probe = gst_element_factory_create(paf_factory, nullptr);
    have_instance = probe && g_object_class_find_property(G_OBJECT_GET_CLASS(probe), "instance");
    if (probe) gst_object_unref(probe);
    gst_object_unref(paf_factory);
  }
  const std::string desc = describe_pipeline(*cam, r->opts, have_instance);
  GError *err = nullptr;
  GstElement *pipeline =
      gst_parse_launch_full(desc.c_str(), nullptr, GST_PARSE_FLAG_FATAL_ERRORS, &err);
  if (!pipeline) {
    finish(cam, CameraState::Offline,
           std::string("cannot build the pipeline: ") + (err ? err->message : "?"), true);
    g_clear_error(&err);
    return;
  }
  cam->pipeline = pipeline;
  cam->paf = gst_bin_get_by_name(GST_BIN(pipeline), "paf");
  GstElement *src = gst_bin_get_by_name(GST_BIN(pipeline), "src");
  g_signal_connect(src, "source-setup", G_CALLBACK(on_source_setup), nullptr);
  gst_object_unref(src);
  {
    std::lock_guard<std::mutex> guard(cam->lock);
    cam->have_previous = false;
    cam->last_frame_us = 0;
    cam->entered_us.clear();
  }
  add_probe(pipeline, "entry", "sink", on_frame_entered, cam);
  add_probe(pipeline, "end", "sink", on_frame_done, cam);
  GstBus *bus = gst_element_get_bus(pipeline);
  cam->bus_watch = gst_bus_add_watch(bus, on_bus, cam);
  gst_object_unref(bus);
  cam->built_us = g_get_monotonic_time();
  // Going to PLAYING loads the model (seconds): off the main loop, which keeps
  // serving /metrics, signals and the other cameras meanwhile. A failure is
  // posted on the bus, which on_bus handles; a teardown meanwhile waits for it
  // (GStreamer serialises state changes).
  gst_object_ref(pipeline);
  std::thread([pipeline] {
    gst_element_set_state(pipeline, GST_STATE_PLAYING);
    gst_object_unref(pipeline);
  }).detach();
}

gboolean on_bus(GstBus *, GstMessage *msg, gpointer data) {
  auto *cam = static_cast<Camera *>(data);
  Runner *r = cam->runner;
  if (GST_MESSAGE_SRC(msg) == GST_OBJECT(cam->pipeline) && GST_MESSAGE_TYPE(msg) != GST_MESSAGE_EOS)
    return G_SOURCE_CONTINUE;
  switch (GST_MESSAGE_TYPE(msg)) {
    case GST_MESSAGE_ERROR: {
      GError *err = nullptr;
      gchar *debug = nullptr;
      gst_message_parse_error(msg, &err, &debug);
      std::string reason = err ? err->message : "error";
      g_printerr("gst-pose-run: %s: error from %s: %s\n", cam->cfg.name.c_str(),
                 GST_OBJECT_NAME(GST_MESSAGE_SRC(msg)), reason.c_str());
      if (debug && g_getenv("GST_POSE_RUN_DEBUG")) g_printerr("  %s\n", debug);
      g_clear_error(&err);
      g_free(debug);
      cam->bus_watch = 0;  // removed by returning G_SOURCE_REMOVE
      if (r->stopping)
        finish(cam, CameraState::Offline, "stopped after an error: " + reason, false);
      else if (cam->cfg.live)
        reconnect(cam, reason);
      else
        finish(cam, CameraState::Offline, reason, true);
      return G_SOURCE_REMOVE;
    }
    case GST_MESSAGE_EOS:
      cam->bus_watch = 0;
      if (r->stopping)
        finish(cam, CameraState::Ended, "stopped", false);
      else if (cam->cfg.live)
        reconnect(cam, "the stream ended");
      else
        finish(cam, CameraState::Ended, "end of file", false);
      return G_SOURCE_REMOVE;
    case GST_MESSAGE_ELEMENT: {
      const GstStructure *s = gst_message_get_structure(msg);
      const gchar *location = s ? gst_structure_get_string(s, "location") : nullptr;
      if (location && gst_structure_has_name(s, "splitmuxsink-fragment-opened"))
        cam->open_segment = location;
      else if (location && gst_structure_has_name(s, "splitmuxsink-fragment-closed") &&
               cam->open_segment == location)
        cam->open_segment.clear();
      break;
    }
    case GST_MESSAGE_WARNING: {
      GError *err = nullptr;
      gst_message_parse_warning(msg, &err, nullptr);
      g_printerr("gst-pose-run: %s: warning from %s: %s\n", cam->cfg.name.c_str(),
                 GST_OBJECT_NAME(GST_MESSAGE_SRC(msg)), err ? err->message : "?");
      g_clear_error(&err);
      break;
    }
    default:
      break;
  }
  return G_SOURCE_CONTINUE;
}

// --- health -------------------------------------------------------------------

std::vector<CameraHealth> snapshot(Runner *r) {
  std::vector<CameraHealth> out;
  const gint64 now = g_get_monotonic_time();
  for (auto &cam : r->cameras) {
    std::lock_guard<std::mutex> guard(cam->lock);
    CameraHealth h = cam->health;
    h.name = cam->cfg.name;
    h.last_frame_age_s =
        cam->last_done_us ? static_cast<double>(now - cam->last_done_us) / 1e6 : -1.0;
    out.push_back(std::move(h));
  }
  return out;
}

void on_metrics(SoupServer *, SoupServerMessage *msg, const char *, GHashTable *, gpointer data) {
  auto *r = static_cast<Runner *>(data);
  const char *method = soup_server_message_get_method(msg);
  if (g_strcmp0(method, "GET") != 0 && g_strcmp0(method, "HEAD") != 0) {
    soup_server_message_set_status(msg, SOUP_STATUS_METHOD_NOT_ALLOWED, nullptr);
    return;
  }
  const std::string body = pose::run::render_prometheus(snapshot(r));
  soup_server_message_set_response(msg, "text/plain; version=0.0.4; charset=utf-8",
                                   SOUP_MEMORY_COPY, body.data(), body.size());
  soup_server_message_set_status(msg, SOUP_STATUS_OK, nullptr);
}

// Every second: stalled cameras, and the table every table-interval.
gboolean on_tick(gpointer data) {
  auto *r = static_cast<Runner *>(data);
  const gint64 now = g_get_monotonic_time();
  if (!r->stopping) {
    for (auto &cam : r->cameras) {
      if (!cam->pipeline || !cam->cfg.live) continue;
      gint64 last;
      bool started;
      {
        std::lock_guard<std::mutex> guard(cam->lock);
        started = cam->last_frame_us != 0;
        last = started ? cam->last_frame_us : cam->built_us;
      }
      const double idle_s = static_cast<double>(now - last) / 1e6;
      const double limit_s = started ? cam->cfg.stall_timeout_s : cam->cfg.start_timeout_s;
      if (idle_s > limit_s) {
        char reason[112];
        g_snprintf(reason, sizeof reason,
                   started ? "no frame for %.1f s (stall-timeout %.1f s)"
                           : "no first frame in %.1f s (start-timeout %.1f s)",
                   idle_s, limit_s);
        reconnect(cam.get(), reason);
      }
    }
  }
  const double since_table = static_cast<double>(now - r->last_table_us) / 1e6;
  if (r->opts.table_interval_s > 0 && since_table >= r->opts.table_interval_s) {
    for (auto &cam : r->cameras) {
      std::lock_guard<std::mutex> guard(cam->lock);
      cam->health.fps =
          static_cast<double>(cam->health.frames_processed - cam->processed_at_last_table) /
          since_table;
      cam->processed_at_last_table = cam->health.frames_processed;
    }
    r->last_table_us = now;
    std::fputs(pose::run::render_table(snapshot(r)).c_str(), stdout);
    std::fflush(stdout);
  }
  return G_SOURCE_CONTINUE;
}

// --- stopping -------------------------------------------------------------------

gboolean on_eos_timeout(gpointer data) {
  auto *r = static_cast<Runner *>(data);
  g_printerr("gst-pose-run: cameras did not finish within %.0f s of the stop signal; aborting\n",
             r->opts.eos_timeout_s);
  std::fflush(nullptr);
  _exit(1);
}

gboolean on_signal(gpointer data) {
  auto *r = static_cast<Runner *>(data);
  if (++r->signals > 1) {
    g_printerr("gst-pose-run: second signal: aborting (recordings may be unfinished)\n");
    std::fflush(nullptr);
    _exit(130);
  }
  g_printerr("gst-pose-run: stopping: end of stream sent to every camera (again to abort)\n");
  r->stopping = true;
  for (auto &cam : r->cameras) {
    if (cam->retry_source) {
      g_source_remove(cam->retry_source);
      cam->retry_source = 0;
    }
    bool had_frames;
    {
      std::lock_guard<std::mutex> guard(cam->lock);
      had_frames = cam->last_frame_us != 0;
    }
    // A camera still connecting (no frame yet) has nothing to finish, and an
    // end-of-stream sent before it plays could be lost: it is stopped at once.
    if (cam->pipeline && had_frames)
      gst_element_send_event(cam->pipeline, gst_event_new_eos());
    else if (!cam->finished)
      finish(cam.get(), CameraState::Ended, "stopped", false);
  }
  g_timeout_add(static_cast<guint>(r->opts.eos_timeout_s * 1000), on_eos_timeout, r);
  return G_SOURCE_CONTINUE;
}

// --- configuration --------------------------------------------------------------

bool file_exists(const std::string &path) { return g_file_test(path.c_str(), G_FILE_TEST_EXISTS); }

bool dir_usable(const std::string &path) {
  return g_mkdir_with_parents(path.c_str(), 0755) == 0 &&
         g_file_test(path.c_str(), G_FILE_TEST_IS_DIR);
}

std::string model_problem(const std::string &model) {
  if (is_model_file(model)) return file_exists(model) ? "" : "model file '" + model + "' not found";
  const auto preset = pose::find_model_preset(model);
  if (!preset) {
    std::string names;
    for (const auto &p : pose::model_presets())
      names += (names.empty() ? "" : ", ") + std::string(p.name);
    for (auto a : pose::model_alias_names()) names += ", " + std::string(a);
    return "unknown model '" + model + "' (one of " + names + ", or a model file)";
  }
  if (pose::find_model_file(preset->relative_path).empty()) {
    std::string dirs;
    for (const auto &d : pose::model_search_dirs()) dirs += (dirs.empty() ? "" : ", ") + d;
    return "model '" + model + "' needs " + std::string(preset->relative_path) +
           ", which is not under " + dirs +
           " (install it with gst-pose-fetch-model, or scripts/fetch-model.sh in a source tree)";
  }
  return "";
}

bool read_config(const std::string &path, std::vector<pose::run::RawGroup> *groups,
                 std::string *error) {
  gchar *text = nullptr;
  gsize length = 0;
  GError *err = nullptr;
  if (!g_file_get_contents(path.c_str(), &text, &length, &err)) {
    *error = path + ": " + err->message;
    g_error_free(err);
    return false;
  }
  const std::string content(text, length);
  g_free(text);
  GKeyFile *kf = g_key_file_new();
  if (!g_key_file_load_from_data(kf, content.data(), content.size(), G_KEY_FILE_NONE, &err)) {
    *error = path + ": " + err->message;
    g_error_free(err);
    g_key_file_free(kf);
    return false;
  }
  // GKeyFile merges a repeated [name]: each header is taken from the text.
  for (const auto &[name, line] : pose::run::scan_group_headers(content)) {
    pose::run::RawGroup g;
    g.name = name;
    g.line = line;
    bool seen = false;
    for (const auto &prev : *groups) seen = seen || prev.name == name;
    if (!seen) {
      gchar **keys = g_key_file_get_keys(kf, name.c_str(), nullptr, nullptr);
      for (gchar **k = keys; k && *k; ++k) {
        gchar *v = g_key_file_get_string(kf, name.c_str(), *k, nullptr);
        g.keys.emplace_back(*k, v ? v : "");
        g_free(v);
      }
      g_strfreev(keys);
    }
    groups->push_back(std::move(g));
  }
  g_key_file_free(kf);
  return true;
}

// A plain path on the command line is taken as a file.
std::string as_uri(const std::string &arg) {
  if (arg.find("://") != std::string::npos) return arg;
  gchar *uri = gst_filename_to_uri(arg.c_str(), nullptr);
  std::string out = uri ? uri : arg;
  g_free(uri);
  return out;
}

// URIs from gst_filename_to_uri are percent-escaped: the file check needs the path.
bool uri_file_exists(const std::string &path) {
  gchar *unescaped = g_uri_unescape_string(path.c_str(), nullptr);
  const bool ok = unescaped && file_exists(unescaped);
  g_free(unescaped);
  return ok;
}

}  // namespace

int main(int argc, char **argv) {
  Options opts;
  gchar *config = nullptr, *json_dir = nullptr, *mqtt = nullptr;
  gint metrics_port = -1, rtsp_port = 8554;
  gdouble table_interval = 5.0, eos_timeout = 30.0;
  const GOptionEntry entries[] = {
      {"config", 'c', 0, G_OPTION_ARG_FILENAME, &config,
       "Cameras from a key file, one [group] per camera (docs/USAGE.md, Cameras)", "FILE"},
      {"json-dir", 'j', 0, G_OPTION_ARG_FILENAME, &json_dir,
       "Each camera appends its gst-pose/1 lines to DIR/<camera>.jsonl", "DIR"},
      {"mqtt", 'm', 0, G_OPTION_ARG_STRING, &mqtt,
       "Broker mqtt://[user[:password]@]host[:port]: people to gst-pose/<camera>/poses, state "
       "(retained) to gst-pose/<camera>/status",
       "URL"},
      {"metrics-port", 'p', 0, G_OPTION_ARG_INT, &metrics_port,
       "Serve Prometheus metrics at http://*:N/metrics (0: any free port, printed)", "N"},
      {"rtsp-port", 0, 0, G_OPTION_ARG_INT, &rtsp_port,
       "Port of the RTSP re-stream (cameras with restream=true), default 8554", "N"},
      {"table-interval", 0, 0, G_OPTION_ARG_DOUBLE, &table_interval,
       "Seconds between health tables on stdout (0: none), default 5", "S"},
      {"eos-timeout", 0, 0, G_OPTION_ARG_DOUBLE, &eos_timeout,
       "Seconds the cameras get to finish after SIGINT/SIGTERM, default 30", "S"},
      {nullptr, 0, 0, G_OPTION_ARG_NONE, nullptr, nullptr, nullptr}};
  GOptionContext *context = g_option_context_new("[URI...] - run pose estimation on many cameras");
  g_option_context_set_summary(
      context,
      "Each camera (a [group] of --config, or a URI: file, rtsp, v4l2, http, named cam0, cam1, "
      "...)\nruns in this process, is rebuilt alone with backoff when it drops or stalls, and "
      "reports its health.");
  g_option_context_add_main_entries(context, entries, nullptr);
  g_option_context_add_group(context, gst_init_get_option_group());
  GError *err = nullptr;
  if (!g_option_context_parse(context, &argc, &argv, &err)) {
    g_printerr("gst-pose-run: %s\n", err->message);
    g_error_free(err);
    g_option_context_free(context);
    return 2;
  }
  g_option_context_free(context);
  opts.config_file = config ? config : "";
  opts.json_dir = json_dir ? json_dir : "";
  opts.mqtt = mqtt ? mqtt : "";
  opts.metrics_port = metrics_port;
  opts.rtsp_port = rtsp_port;
  opts.table_interval_s = table_interval;
  opts.eos_timeout_s = eos_timeout;
  g_free(config);
  g_free(json_dir);
  g_free(mqtt);
  while (!opts.mqtt.empty() && opts.mqtt.back() == '/') opts.mqtt.pop_back();

  // Everything is checked before anything starts.
  if (!opts.mqtt.empty()) {
    pose::mqtt::Url url;
    std::string why;
    if (!pose::mqtt::parse_url(opts.mqtt + "/check", &url, &why) ||
        opts.mqtt.find('/', opts.mqtt.find("://") + 3) != std::string::npos) {
      g_printerr(
          "gst-pose-run: --mqtt '%s': %s\n", opts.mqtt.c_str(),
          why.empty() ? "write mqtt://[user[:password]@]host[:port] (no topic)" : why.c_str());
      return 2;
    }
  }
  if (!opts.json_dir.empty() && !dir_usable(opts.json_dir)) {
    g_printerr("gst-pose-run: --json-dir '%s' is not a usable folder\n", opts.json_dir.c_str());
    return 2;
  }
  pose::run::RunDefaults defaults;
  defaults.json_dir = opts.json_dir;
  defaults.mqtt = !opts.mqtt.empty();
  pose::run::Environment env;
  env.file_exists = uri_file_exists;
  env.dir_usable = dir_usable;
  env.model_problem = model_problem;
  std::vector<CameraConfig> configs;
  std::string error;
  if (!opts.config_file.empty()) {
    std::vector<pose::run::RawGroup> groups;
    if (!read_config(opts.config_file, &groups, &error) ||
        !pose::run::build_cameras(opts.config_file, groups, defaults, env, &configs, &error)) {
      g_printerr("gst-pose-run: %s\n", error.c_str());
      return 2;
    }
  }
  std::vector<std::string> uris;
  for (int i = 1; i < argc; ++i) uris.push_back(as_uri(argv[i]));
  if (!pose::run::cameras_from_uris(uris, 0, defaults, env, &configs, &error)) {
    g_printerr("gst-pose-run: %s\n", error.c_str());
    return 2;
  }
  if (configs.empty()) {
    g_printerr("gst-pose-run: no camera: give --config FILE or URIs (--help)\n");
    return 2;
  }
  if (!gst_element_factory_find("posepaf")) {
    g_printerr(
        "gst-pose-run: the pose plugin is not found (GST_PLUGIN_PATH; a plugin that "
        "failed to load once is blacklisted until its registry is deleted: "
        "gst-inspect-1.0 -b)\n");
    return 1;
  }

  Runner runner;
  runner.opts = opts;
  runner.loop = g_main_loop_new(nullptr, FALSE);
  gchar host[256] = "host";
  gethostname(host, sizeof host - 1);
  bool any_restream = false;
  for (CameraConfig &c : configs) {
    auto cam = std::make_unique<Camera>();
    cam->runner = &runner;
    cam->backoff = std::make_unique<pose::run::Backoff>(c.backoff_min_s, c.backoff_max_s);
    cam->cfg = c;
    any_restream = any_restream || c.restream;
    if (!opts.mqtt.empty()) {
      pose::mqtt::Config mc;
      std::string why;
      pose::mqtt::parse_url(opts.mqtt + "/status", &mc.url, &why);
      mc.client_id =
          std::string("gst-pose-run-") + host + "-" + std::to_string(getpid()) + "-" + c.name;
      mc.retain = true;
      mc.will_topic = "gst-pose/" + c.name + "/status";
      mc.will_payload = status_payload(c.name, "offline", "gst-pose-run went away", 0);
      cam->status = std::make_unique<pose::mqtt::Publisher>(
          mc, [name = c.name](pose::mqtt::Event e, const std::string &detail) {
            if (e == pose::mqtt::Event::ConnectionFailed || e == pose::mqtt::Event::AuthFailed)
              g_printerr("gst-pose-run: %s: status broker: %s\n", name.c_str(), detail.c_str());
          });
      if (!cam->status->start(&why)) {
        g_printerr("gst-pose-run: --mqtt: %s\n", why.c_str());
        return 2;
      }
    }
    runner.cameras.push_back(std::move(cam));
  }

  if (opts.metrics_port >= 0) {
    runner.metrics = soup_server_new("server-header", "gst-pose-run", nullptr);
    soup_server_add_handler(runner.metrics, "/metrics", on_metrics, &runner, nullptr);
    if (!soup_server_listen_all(runner.metrics, static_cast<guint>(opts.metrics_port),
                                static_cast<SoupServerListenOptions>(0), &err)) {
      g_printerr("gst-pose-run: --metrics-port %d: %s\n", opts.metrics_port, err->message);
      return 2;
    }
    GSList *uris_listening = soup_server_get_uris(runner.metrics);
    for (GSList *u = uris_listening; u; u = u->next) {
      gchar *s = g_uri_to_string(static_cast<GUri *>(u->data));
      g_printerr("gst-pose-run: metrics at %smetrics\n", s);
      g_free(s);
    }
    g_slist_free_full(uris_listening, reinterpret_cast<GDestroyNotify>(g_uri_unref));
  }
  if (any_restream) {
    runner.rtsp = gst_rtsp_server_new();
    gst_rtsp_server_set_service(runner.rtsp, std::to_string(opts.rtsp_port).c_str());
    GstRTSPMountPoints *mounts = gst_rtsp_server_get_mount_points(runner.rtsp);
    for (auto &cam : runner.cameras) {
      if (!cam->cfg.restream) continue;
      // intervideosrc repeats the last frame (then black) while the camera is
      // away, so a viewer stays connected through a reconnect.
      const std::string launch =
          "( intervideosrc channel=" + quoted("gst-pose-run-" + cam->cfg.name) +
          " ! videoconvert ! x264enc tune=zerolatency speed-preset=superfast "
          "key-int-max=50 ! rtph264pay name=pay0 pt=96 config-interval=-1 )";
      GstRTSPMediaFactory *factory = gst_rtsp_media_factory_new();
      gst_rtsp_media_factory_set_launch(factory, launch.c_str());
      gst_rtsp_media_factory_set_shared(factory, TRUE);
      gst_rtsp_mount_points_add_factory(mounts, ("/" + cam->cfg.name).c_str(), factory);
      g_printerr("gst-pose-run: %s re-streamed at rtsp://%s:%d/%s\n", cam->cfg.name.c_str(), host,
                 opts.rtsp_port, cam->cfg.name.c_str());
    }
    g_object_unref(mounts);
    if (gst_rtsp_server_attach(runner.rtsp, nullptr) == 0) {
      g_printerr("gst-pose-run: --rtsp-port %d: cannot listen (port in use?)\n", opts.rtsp_port);
      return 2;
    }
  }

  g_unix_signal_add(SIGINT, on_signal, &runner);
  g_unix_signal_add(SIGTERM, on_signal, &runner);
  runner.last_table_us = g_get_monotonic_time();
  g_timeout_add(1000, on_tick, &runner);
  for (auto &cam : runner.cameras) {
    g_printerr("gst-pose-run: %s <- %s\n", cam->cfg.name.c_str(), cam->cfg.uri.c_str());
    set_state(cam.get(), CameraState::Starting, "");
    start_camera(cam.get());
  }
  g_main_loop_run(runner.loop);

  // Each camera's last state reaches the broker before the process goes.
  for (auto &cam : runner.cameras) {
    teardown(cam.get());
    if (cam->failed) runner.exit_status = 1;
    if (cam->status) {
      if (!cam->status->flush(std::chrono::seconds(5)))
        g_printerr("gst-pose-run: %s: status not delivered to the broker\n", cam->cfg.name.c_str());
      cam->status->stop();
    }
  }
  std::fputs(pose::run::render_table(snapshot(&runner)).c_str(), stdout);
  if (runner.metrics) g_object_unref(runner.metrics);
  if (runner.rtsp) g_object_unref(runner.rtsp);
  g_main_loop_unref(runner.loop);
  return runner.exit_status;
}
