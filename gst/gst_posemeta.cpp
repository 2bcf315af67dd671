/* gst-pose: posemeta, exports and imports GstPoseMeta as JSON.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
/**
 * SECTION:element-posemeta
 * @title: posemeta
 *
 * Writes the #GstPoseMeta of each frame as JSON, posts it on the bus, or reads
 * saved keypoints back onto the frames. Video passes through untouched.
 *
 * #GstPoseMetaElement:mode=export (default) writes one JSON object per frame
 * to #GstPoseMetaElement:location: with format=json one line per frame into a
 * file (`-` is stdout), the gst-pose schema of docs/METADATA.md; with
 * format=openpose one OpenPose `--write_json` file per frame into the
 * directory `location` (created if missing), named as OpenPose names them:
 * `<image>_keypoints.json` for a still image, `<video>_<12-digit
 * frame>_keypoints.json` for a video file, `<12-digit frame>_keypoints.json`
 * for a stream (#GstPoseMetaElement:keypoint-scale and
 * #GstPoseMetaElement:part-candidates are OpenPose's --keypoint_scale and
 * --part_candidates). A frame without a #GstPoseMeta is written with an empty people
 * list. Without a location nothing is written (useful with post-messages).
 * The file is opened in start() (an unwritable location fails the state
 * change with an error) and flushed after every frame and at EOS.
 *
 * With a location `mqtt://[user[:password]@]host[:port]/topic` (`mqtts://` for
 * TLS) each frame's message is published to an MQTT broker instead (the topic's
 * `{source}` is #GstPoseMetaElement:source), from a network thread that never
 * holds up the stream: a bounded queue (#GstPoseMetaElement:max-queued,
 * #GstPoseMetaElement:queue-full), reconnection with backoff, QoS 1 messages
 * resent until acknowledged, EOS held until the queue is delivered (at most
 * #GstPoseMetaElement:flush-timeout). docs/METADATA.md, section MQTT.
 *
 * Every message (file line, MQTT payload, bus `json`) is the same gst-pose/1
 * object: `schema`, `source`, wall-clock `timestamp`, then the frame.
 *
 * #GstPoseMetaElement:mode=import reads such a JSON-lines file (the whole file
 * in start(), so a malformed line fails at once, with its line number; a
 * binary or empty file is an error too, and a last line cut off without a
 * newline is a warning, the frames before it still attach), or a
 * directory of OpenPose files (any `*_keypoints.json` whose name ends in a
 * 12-digit frame number), and attaches a #GstPoseMeta to the frame with the
 * same index, counted from 0 at the first buffer after start. A meta already on
 * the buffer is replaced. Coordinates are rescaled when the stored frame size
 * differs from the video's; OpenPose files carry no size, so theirs are taken
 * to be in the video's pixels.
 *
 * Frames are counted from 0 at the first buffer after start(); seeks and
 * flushes do not reset the count.
 *
 * ## Bus messages
 * With #GstPoseMetaElement:post-messages=true, an element message named
 * `pose` per frame (both modes; in import mode it describes what was attached)
 * with the fields:
 *
 * - `frame` (guint64): the frame index
 * - `pts` (guint64): the buffer's PTS, GST_CLOCK_TIME_NONE if none
 * - `running-time` (guint64): the PTS as running time, GST_CLOCK_TIME_NONE if none
 * - `layout` (string): the skeleton layout, e.g. "coco-18"
 * - `width`, `height` (guint): frame size the coordinates refer to
 * - `n-people` (guint): number of people
 * - `json` (string): the frame in the gst-pose JSON schema (one line)
 * - `people` (GstValueList of GstStructure `person`): per person `id` (gint,
 *   -1 unless posetrack ran), `score` (gfloat), `bbox-x`, `bbox-y`,
 *   `bbox-width`, `bbox-height` (gfloat), `predicted` (gboolean, %TRUE for a
 *   pose posetrack predicted on a frame the network skipped) and `keypoints` (GstValueArray of gfloat: x, y, confidence per layout
 *   keypoint, 0, 0, 0 for a missing one)
 *
 * Metadata read: #GstPoseMeta (export). Written: #GstPoseMeta (import).
 *
 * ## Example launch lines
 * |[
 * gst-launch-1.0 videotestsrc num-buffers=5 ! posemeta location=- ! fakesink
 * ]|
 * |[
 * gst-launch-1.0 filesrc location=tfpose-p3.jpg ! jpegdec ! videoconvert ! posepaf ! poseparse ! posemeta location=p3.jsonl post-messages=true ! fakesink
 * ]|
 * |[
 * gst-launch-1.0 videotestsrc num-buffers=5 ! posemeta format=openpose location=openpose-json ! fakesink
 * ]|
 */
#include <gst/base/gstbasetransform.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include <glib/gstdio.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "gst/pose/pose_json.h"
#include "gst/pose/pose_meta.h"
#include "gst/pose/pose_tensor_meta.h"
#include "pose/models.h"
#include "pose/parse/parse.h"
#include "pose/io/regular_file.h"
#include "pose_tensor_glue.h"
#include "posemeta_mqtt.h"

// Shared with posemeta_mqtt.cpp.
GST_DEBUG_CATEGORY(gst_pose_meta_element_debug);
#define GST_CAT_DEFAULT gst_pose_meta_element_debug

/* --- enums --------------------------------------------------------------- */

/**
 * GstPoseMetaMode:
 * @GST_POSE_META_MODE_EXPORT: write each frame's meta (file, directory, bus)
 * @GST_POSE_META_MODE_IMPORT: read keypoints and attach them to the frames
 */
typedef enum {
  GST_POSE_META_MODE_EXPORT = 0,
  GST_POSE_META_MODE_IMPORT = 1,
} GstPoseMetaMode;

/**
 * GstPoseMetaFormat:
 * @GST_POSE_META_FORMAT_JSON: gst-pose JSON lines, one object per frame
 * @GST_POSE_META_FORMAT_OPENPOSE: OpenPose --write_json, one file per frame
 */
typedef enum {
  GST_POSE_META_FORMAT_JSON = 0,
  GST_POSE_META_FORMAT_OPENPOSE = 1,
} GstPoseMetaFormat;

static GType gst_pose_meta_keypoint_scale_get_type(void) {
  static gsize id = 0;
  // The values are OpenPose's --keypoint_scale numbers.
  static const GEnumValue values[] = {
      {GST_POSE_KEYPOINT_SCALE_PIXELS, "Frame pixels (OpenPose --keypoint_scale 0)", "pixels"},
      {GST_POSE_KEYPOINT_SCALE_ZERO_TO_ONE, "0..1, top-left to bottom-right pixel (OpenPose 3)",
       "zero-to-one"},
      {GST_POSE_KEYPOINT_SCALE_PLUS_MINUS_ONE, "-1..1, top-left to bottom-right pixel (OpenPose 4)",
       "plus-minus-one"},
      {0, nullptr, nullptr}};
  if (g_once_init_enter(&id))
    g_once_init_leave(&id, g_enum_register_static("GstPoseMetaKeypointScale", values));
  return static_cast<GType>(id);
}

static GType gst_pose_meta_mode_get_type(void) {
  static gsize id = 0;
  static const GEnumValue values[] = {
      {GST_POSE_META_MODE_EXPORT, "Write each frame's pose metadata", "export"},
      {GST_POSE_META_MODE_IMPORT, "Attach pose metadata read from location", "import"},
      {0, nullptr, nullptr}};
  if (g_once_init_enter(&id))
    g_once_init_leave(&id, g_enum_register_static("GstPoseMetaMode", values));
  return static_cast<GType>(id);
}

static GType gst_pose_meta_format_get_type(void) {
  static gsize id = 0;
  static const GEnumValue values[] = {
      {GST_POSE_META_FORMAT_JSON, "gst-pose JSON lines (one object per frame)", "json"},
      {GST_POSE_META_FORMAT_OPENPOSE, "OpenPose --write_json (one file per frame)", "openpose"},
      {0, nullptr, nullptr}};
  if (g_once_init_enter(&id))
    g_once_init_leave(&id, g_enum_register_static("GstPoseMetaFormat", values));
  return static_cast<GType>(id);
}

/* --- instance ------------------------------------------------------------- */

enum {
  PROP_0,
  PROP_MODE,
  PROP_FORMAT,
  PROP_LOCATION,
  PROP_POST_MESSAGES,
  PROP_LAYOUT,
  PROP_SOURCE,
  PROP_MQTT_FIRST,  // qos ... undelivered (posemeta_mqtt.h)
  PROP_KEYPOINT_SCALE = PROP_MQTT_FIRST + kPoseMetaMqttPropertyCount,
  PROP_PART_CANDIDATES,
  PROP_SOURCE_FRAMES,
  PROP_APPEND,
};

#define DEFAULT_MODE GST_POSE_META_MODE_EXPORT
#define DEFAULT_FORMAT GST_POSE_META_FORMAT_JSON
#define DEFAULT_LOCATION nullptr
#define DEFAULT_POST_MESSAGES FALSE
#define DEFAULT_LAYOUT "coco-18"
#define DEFAULT_SOURCE nullptr
#define DEFAULT_KEYPOINT_SCALE GST_POSE_KEYPOINT_SCALE_PIXELS
#define DEFAULT_PART_CANDIDATES FALSE
#define DEFAULT_SOURCE_FRAMES FALSE
#define DEFAULT_APPEND FALSE

namespace {

constexpr const char *kKeypointsSuffix = "_keypoints.json";
constexpr size_t kFrameDigits = 12;

struct Settings {
  GstPoseMetaMode mode = DEFAULT_MODE;
  GstPoseMetaFormat format = DEFAULT_FORMAT;
  std::string location;  // empty: none
  bool post_messages = DEFAULT_POST_MESSAGES;
  std::string layout = DEFAULT_LAYOUT;
  std::string source;         // empty: "<pipeline>.<element>"
  PoseMetaMqttSettings mqtt;  // location mqtt://...
  // format=openpose export
  GstPoseKeypointScale keypoint_scale = DEFAULT_KEYPOINT_SCALE;
  bool part_candidates = DEFAULT_PART_CANDIDATES;
  // The buffer offset is the source's frame counter: write source_frame and dropped.
  bool source_frames = DEFAULT_SOURCE_FRAMES;
  bool append = DEFAULT_APPEND;  // format=json file: add to its end instead of replacing it
};

}  // namespace

struct GstPoseMetaElementPrivate {
  std::mutex lock;  // guards settings
  Settings settings;

  // Streaming state, touched only between start() and stop().
  Settings active;  // snapshot taken in start()
  FILE *file = nullptr;
  bool file_is_stdout = false;
  guint64 frame = 0;
  // source-frames: the previous message's source frame, for "dropped".
  bool have_source_frame = false;
  guint64 last_source_frame = 0;
  GstVideoInfo info;
  bool have_info = false;
  // Imported frames: a holder buffer per frame index carrying the meta.
  std::map<guint64, GstBuffer *> imported;
  std::string source;  // resolved in start()
  // OpenPose export names: the input file (upstream URI query), once per stream.
  bool input_known = false;
  std::string input_path;  // empty: a stream
  bool input_is_image = false;
  bool warned_no_tensor = false;
  std::unique_ptr<PoseMetaMqtt> mqtt;  // location mqtt://...

  explicit GstPoseMetaElementPrivate(GstElement *element) : mqtt(new PoseMetaMqtt(element)) {
    gst_video_info_init(&info);
  }
  ~GstPoseMetaElementPrivate() { clear_imported(); }
  void clear_imported() {
    for (auto &kv : imported) gst_buffer_unref(kv.second);
    imported.clear();
  }
};

G_DECLARE_FINAL_TYPE(GstPoseMetaElement, gst_pose_meta_element, GST, POSE_META_ELEMENT,
                     GstBaseTransform)

struct _GstPoseMetaElement {
  GstBaseTransform parent;
  GstPoseMetaElementPrivate *priv;
};
// The GType is named "GstPosemeta" (not "GstPoseMetaElement", nor
// "GstPoseMeta", which gst_meta_register() already took for the meta) so that
// GStreamer's default instance names are posemeta0, posemeta1, ... like the
// factory name; the C names stay as they are.
typedef GstPoseMetaElement GstPosemeta;
typedef GstPoseMetaElementClass GstPosemetaClass;
G_DEFINE_TYPE(GstPosemeta, gst_pose_meta_element, GST_TYPE_BASE_TRANSFORM)
GST_ELEMENT_REGISTER_DEFINE(posemeta, "posemeta", GST_RANK_NONE, gst_pose_meta_element_get_type());

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE(
    "sink", GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS("video/x-raw(ANY)"));
static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE(
    "src", GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS("video/x-raw(ANY)"));

/* --- import --------------------------------------------------------------- */

static bool import_json_lines(GstPoseMetaElement *self, const Settings &s) {
  GstPoseMetaElementPrivate *priv = self->priv;
  // Only a regular file, opened without blocking: a FIFO at location would
  // hold start() (and the state change) forever.
  std::string text, why;
  if (!pose::read_regular_file(s.location, &text, &why)) {
    GST_ELEMENT_ERROR(self, RESOURCE, OPEN_READ,
                      ("Could not read pose metadata file: %s", why.c_str()),
                      ("posemeta mode=import reads a JSON-lines file that mode=export wrote"));
    return false;
  }
  const gsize length = text.size();
  gchar *contents = static_cast<gchar *>(g_malloc(length + 1));
  std::memcpy(contents, text.data(), length);
  contents[length] = '\0';
  GError *err = nullptr;
  // Not a text file at all (a video given by mistake): say so, with the line
  // of the first NUL byte, instead of reading up to it.
  if (const void *nul = std::memchr(contents, '\0', length)) {
    const gchar *end = static_cast<const gchar *>(nul);
    guint line_of_nul = 1;
    for (const gchar *c = contents; c < end; ++c) line_of_nul += *c == '\n';
    GST_ELEMENT_ERROR(self, STREAM, WRONG_TYPE,
                      ("\"%s\" is not a JSON-lines file", s.location.c_str()),
                      ("line %u holds a NUL byte (binary data); posemeta mode=import reads the "
                       "JSON lines that mode=export writes",
                       line_of_nul));
    g_free(contents);
    return false;
  }
  // A file that ends without a newline may have been cut mid-line (the writer
  // killed, the disk full): that last line is reported and skipped, the frames
  // before it still attach.
  const bool ends_mid_line = length > 0 && contents[length - 1] != '\n';
  gchar **lines = g_strsplit(contents, "\n", -1);
  g_free(contents);
  const guint n_lines = g_strv_length(lines);
  bool ok = true, cut_off = false;
  for (guint i = 0; lines[i] && ok; ++i) {
    const gchar *line = g_strstrip(lines[i]);
    if (!*line) continue;  // blank lines (and the final newline) are fine
    GstBuffer *holder = gst_buffer_new();
    guint64 frame = 0;
    if (!gst_buffer_add_pose_meta_from_json(holder, line, i + 1, &frame, nullptr, &err)) {
      gst_buffer_unref(holder);
      if (ends_mid_line && i + 1 == n_lines && err->code == GST_POSE_JSON_ERROR_SYNTAX) {
        GST_ELEMENT_WARNING(
            self, STREAM, DECODE,
            ("The last line of \"%s\" is cut off; it is skipped", s.location.c_str()),
            ("%s (the file ends without a newline); the %zu frames before it "
             "are attached",
             err->message, priv->imported.size()));
        g_clear_error(&err);
        cut_off = true;
        break;
      }
      GST_ELEMENT_ERROR(self, STREAM, DECODE,
                        ("Malformed pose JSON in \"%s\": %s", s.location.c_str(), err->message),
                        (nullptr));
      g_clear_error(&err);
      ok = false;
      break;
    }
    auto it = priv->imported.find(frame);
    if (it != priv->imported.end()) {
      GST_WARNING_OBJECT(self, "line %u: frame %" G_GUINT64_FORMAT " repeated, keeping the last",
                         i + 1, frame);
      gst_buffer_unref(it->second);
    }
    priv->imported[frame] = holder;
  }
  if (ok && priv->imported.empty()) {
    GST_ELEMENT_ERROR(self, STREAM, DECODE, ("\"%s\" holds no pose frames", s.location.c_str()),
                      ("the file is %s; posemeta mode=import reads the JSON lines (one frame per "
                       "line) that mode=export writes",
                       length == 0 ? "empty"
                       : cut_off   ? "one line, cut off"
                                   : "blank"));
    ok = false;
  }
  g_strfreev(lines);
  GST_INFO_OBJECT(self, "read %zu frames from %s", priv->imported.size(), s.location.c_str());
  return ok;
}

// Frame index of an OpenPose file name "<anything><12 digits>_keypoints.json".
static bool openpose_frame_of(const char *name, guint64 *frame) {
  const size_t len = std::strlen(name), suffix = std::strlen(kKeypointsSuffix);
  if (len < suffix + kFrameDigits || std::strcmp(name + len - suffix, kKeypointsSuffix) != 0)
    return false;
  const char *digits = name + len - suffix - kFrameDigits;
  for (size_t i = 0; i < kFrameDigits; ++i)
    if (!g_ascii_isdigit(digits[i])) return false;
  *frame = g_ascii_strtoull(std::string(digits, kFrameDigits).c_str(), nullptr, 10);
  return true;
}

static bool import_openpose_dir(GstPoseMetaElement *self, const Settings &s) {
  GstPoseMetaElementPrivate *priv = self->priv;
  GError *err = nullptr;
  GDir *dir = g_dir_open(s.location.c_str(), 0, &err);
  if (!dir) {
    GST_ELEMENT_ERROR(
        self, RESOURCE, OPEN_READ,
        ("Could not open OpenPose JSON directory \"%s\": %s", s.location.c_str(), err->message),
        (nullptr));
    g_error_free(err);
    return false;
  }
  // Names with a frame number ("[video_]000000000042_keypoints.json") give
  // their frame; without any, the "<image>_keypoints.json" files of an image
  // export count as frames 0, 1, ... in name order (OpenPose's image_dir order).
  std::vector<std::pair<guint64, std::string>> files;
  std::vector<std::string> unnumbered;
  guint n_entries = 0;
  while (const gchar *name = g_dir_read_name(dir)) {
    ++n_entries;
    guint64 frame = 0;
    if (openpose_frame_of(name, &frame))
      files.emplace_back(frame, name);
    else if (g_str_has_suffix(name, kKeypointsSuffix))
      unnumbered.emplace_back(name);
  }
  g_dir_close(dir);
  if (files.empty()) {
    std::sort(unnumbered.begin(), unnumbered.end());
    for (size_t i = 0; i < unnumbered.size(); ++i) files.emplace_back(i, unnumbered[i]);
  }
  // Nothing to import is an error, as an empty JSON-lines file is: a run that
  // attaches no people because of a wrong folder must not look like success.
  if (files.empty()) {
    GST_ELEMENT_ERROR(self, RESOURCE, NOT_FOUND,
                      ("No OpenPose keypoint files in \"%s\"", s.location.c_str()),
                      ("the folder %s; posemeta format=openpose mode=import reads the "
                       "*_keypoints.json files that OpenPose --write_json (or posemeta "
                       "format=openpose mode=export) writes",
                       n_entries == 0 ? "is empty" : "holds no file named *_keypoints.json"));
    return false;
  }
  bool ok = true;
  for (const auto &[frame, name] : files) {
    gchar *path = g_build_filename(s.location.c_str(), name.c_str(), nullptr);
    std::string contents, why;
    GstBuffer *holder = gst_buffer_new();
    // Only regular files, opened without blocking: a FIFO named like a
    // keypoints file would hold start() forever. Width and height 0: filled
    // in from the video when attached.
    if (!pose::read_regular_file(path, &contents, &why)) {
      GST_ELEMENT_ERROR(
          self, RESOURCE, OPEN_READ, ("Could not read OpenPose JSON file: %s", why.c_str()),
          ("every *_keypoints.json in \"%s\" must be a regular file", s.location.c_str()));
      gst_buffer_unref(holder);
      ok = false;
    } else if (!gst_buffer_add_pose_meta_from_openpose_json(holder, contents.c_str(), nullptr, 0, 0,
                                                            &err)) {
      GST_ELEMENT_ERROR(self, STREAM, DECODE,
                        ("Could not read OpenPose JSON file \"%s\": %s", path, err->message),
                        (nullptr));
      g_clear_error(&err);
      gst_buffer_unref(holder);
      ok = false;
    } else {
      auto it = priv->imported.find(frame);
      if (it != priv->imported.end()) gst_buffer_unref(it->second);
      priv->imported[frame] = holder;
    }
    g_free(path);
    if (!ok) break;
  }
  GST_INFO_OBJECT(self, "read %zu OpenPose files from %s", priv->imported.size(),
                  s.location.c_str());
  return ok;
}

/* --- export --------------------------------------------------------------- */

static bool open_export(GstPoseMetaElement *self, const Settings &s) {
  GstPoseMetaElementPrivate *priv = self->priv;
  if (s.location.empty()) return true;
  if (posemeta_is_mqtt_location(s.location)) {
    if (s.format != GST_POSE_META_FORMAT_JSON) {
      GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS,
                        ("An MQTT location takes format=json (gst-pose/1 messages)"), (nullptr));
      return false;
    }
    return priv->mqtt->open(s.location, priv->source, s.mqtt);
  }
  if (s.format == GST_POSE_META_FORMAT_OPENPOSE) {
    if (g_mkdir_with_parents(s.location.c_str(), 0755) != 0 ||
        g_access(s.location.c_str(), W_OK) != 0) {
      GST_ELEMENT_ERROR(self, RESOURCE, OPEN_WRITE,
                        ("Could not create or write to directory \"%s\": %s", s.location.c_str(),
                         g_strerror(errno)),
                        (nullptr));
      return false;
    }
    return true;
  }
  if (s.location == "-") {
    priv->file = stdout;
    priv->file_is_stdout = true;
    return true;
  }
  priv->file = g_fopen(s.location.c_str(), s.append ? "ab" : "wb");
  if (!priv->file) {
    GST_ELEMENT_ERROR(
        self, RESOURCE, OPEN_WRITE,
        ("Could not open file \"%s\" for writing: %s", s.location.c_str(), g_strerror(errno)),
        (nullptr));
    return false;
  }
  return true;
}

static bool flush_export(GstPoseMetaElement *self) {
  GstPoseMetaElementPrivate *priv = self->priv;
  if (priv->file && fflush(priv->file) != 0) {
    GST_ELEMENT_ERROR(
        self, RESOURCE, WRITE,
        ("Could not write to \"%s\": %s", priv->active.location.c_str(), g_strerror(errno)),
        (nullptr));
    return false;
  }
  return true;
}

// OpenPose's --part_candidates: every heatmap peak of each part, from the
// tensor meta posepaf attached (poseparse keeps it unless drop-tensor=true),
// found as poseparse finds them with the model's default threshold.
static void part_candidates_of(GstPoseMetaElement *self, GstBuffer *buf,
                               std::vector<gfloat> *candidates, std::vector<guint> *counts) {
  GstPoseMetaElementPrivate *priv = self->priv;
  GstPoseTensorMeta *tm = gst_buffer_get_pose_tensor_meta(buf);
  const int model_index = tm ? static_cast<int>(tm->model_type) : -1;
  if (model_index < 0 || model_index >= static_cast<int>(pose::all_models().size())) {
    if (!priv->warned_no_tensor) {
      priv->warned_no_tensor = true;
      GST_ELEMENT_WARNING(self, STREAM, FORMAT,
                          ("part-candidates needs the pose tensor of posepaf on the buffers"),
                          ("no GstPoseTensorMeta: keep posepaf upstream and poseparse "
                           "drop-tensor=false; the files get empty part candidates"));
    }
    return;
  }
  const auto model = static_cast<pose::ModelType>(model_index);
  const pose::ModelDef &def = pose::model_def(model);
  const pose::ParseParams params = pose::ParseParams::defaults_for(model);
  const pose::TensorView view = gst_pose_tensor_view(tm);
  const pose::CellTransform to_frame = gst_pose_tensor_cell_transform(tm);
  for (int part = 0; part < def.num_parts(); ++part) {
    const int channel = def.layout.heatmap_offset + part;
    std::vector<pose::Peak> peaks;
    if (channel < view.channels)
      peaks = pose::find_peaks(view.channel(channel), view.height, view.width, view.row_stride,
                               view.col_stride, params.peak_threshold, params.max_peaks_per_part,
                               params.refine_radius);
    for (const pose::Peak &pk : peaks) {
      candidates->push_back(static_cast<gfloat>(to_frame.to_frame_x(pk.x)));
      candidates->push_back(static_cast<gfloat>(to_frame.to_frame_y(pk.y)));
      candidates->push_back(pk.score);
    }
    counts->push_back(static_cast<guint>(peaks.size()));
  }
}

// The input file of the stream, as OpenPose names its output after it.
static void find_input(GstPoseMetaElement *self) {
  GstPoseMetaElementPrivate *priv = self->priv;
  if (priv->input_known) return;
  priv->input_known = true;
  GstQuery *query = gst_query_new_uri();
  if (gst_pad_peer_query(GST_BASE_TRANSFORM_SINK_PAD(self), query)) {
    gchar *uri = nullptr;
    gst_query_parse_uri(query, &uri);
    if (uri && g_str_has_prefix(uri, "file:")) {
      gchar *path = g_filename_from_uri(uri, nullptr, nullptr);
      if (path) priv->input_path = path;
      g_free(path);
    }
    g_free(uri);
  }
  gst_query_unref(query);
  // A decoded still image has frame rate 0/1.
  priv->input_is_image =
      !priv->input_path.empty() && priv->have_info && GST_VIDEO_INFO_FPS_N(&priv->info) == 0;
  GST_INFO_OBJECT(self, "OpenPose file names from %s (%s)",
                  priv->input_path.empty() ? "a stream" : priv->input_path.c_str(),
                  priv->input_is_image ? "image" : "video");
}

static bool write_frame(GstPoseMetaElement *self, GstBuffer *buf, const GstPoseMeta *meta,
                        const gchar *json_line) {
  GstPoseMetaElementPrivate *priv = self->priv;
  const Settings &s = priv->active;
  if (s.location.empty()) return true;
  if (priv->mqtt->is_open()) return priv->mqtt->publish(json_line);
  if (s.format == GST_POSE_META_FORMAT_OPENPOSE) {
    const guint width = priv->have_info ? GST_VIDEO_INFO_WIDTH(&priv->info) : 0;
    const guint height = priv->have_info ? GST_VIDEO_INFO_HEIGHT(&priv->info) : 0;
    std::vector<gfloat> candidates;
    std::vector<guint> counts;
    if (s.part_candidates) part_candidates_of(self, buf, &candidates, &counts);
    gchar *text = gst_pose_meta_to_openpose_json_full(meta, s.keypoint_scale, width, height,
                                                      candidates.data(), counts.data(),
                                                      static_cast<guint>(counts.size()));
    // An image gives "<image>_keypoints.json", only frame 0 of it (more frames
    // with a still-image frame rate get the video form).
    gchar *name = gst_pose_openpose_json_filename_for_input(
        priv->input_path.empty() ? nullptr : priv->input_path.c_str(),
        priv->input_is_image && priv->frame == 0, priv->frame);
    gchar *path = g_build_filename(s.location.c_str(), name, nullptr);
    GError *err = nullptr;
    const bool ok = g_file_set_contents(path, text, -1, &err);
    if (!ok) {
      GST_ELEMENT_ERROR(self, RESOURCE, WRITE, ("Could not write \"%s\": %s", path, err->message),
                        (nullptr));
      g_error_free(err);
    }
    g_free(path);
    g_free(name);
    g_free(text);
    return ok;
  }
  if (fputs(json_line, priv->file) < 0 || fputc('\n', priv->file) == EOF) {
    GST_ELEMENT_ERROR(self, RESOURCE, WRITE,
                      ("Could not write to \"%s\": %s", s.location.c_str(), g_strerror(errno)),
                      (nullptr));
    return false;
  }
  // Flushed per frame so a reader following the file sees whole lines.
  return flush_export(self);
}

static GstStructure *person_structure(const GstPoseMeta *meta, guint person) {
  gfloat x, y, w, h;
  gst_pose_meta_get_person_bbox(meta, person, &x, &y, &w, &h);
  GstStructure *s = gst_structure_new(
      "person", "id", G_TYPE_INT, gst_pose_meta_get_person_id(meta, person), "score", G_TYPE_FLOAT,
      gst_pose_meta_get_person_score(meta, person), "bbox-x", G_TYPE_FLOAT, x, "bbox-y",
      G_TYPE_FLOAT, y, "bbox-width", G_TYPE_FLOAT, w, "bbox-height", G_TYPE_FLOAT, h, "predicted",
      G_TYPE_BOOLEAN, gst_pose_meta_get_person_predicted(meta, person), nullptr);
  GValue arr = G_VALUE_INIT;
  gst_value_array_init(&arr, 0);
  guint n = 0;
  const GstPoseKeypoint *kps = gst_pose_meta_get_keypoints(meta, person, &n);
  GValue v = G_VALUE_INIT;
  g_value_init(&v, G_TYPE_FLOAT);
  for (guint k = 0; k < n; ++k) {
    const gfloat vals[3] = {kps[k].visible ? kps[k].x : 0.f, kps[k].visible ? kps[k].y : 0.f,
                            kps[k].visible ? kps[k].confidence : 0.f};
    for (gfloat f : vals) {
      g_value_set_float(&v, f);
      gst_value_array_append_value(&arr, &v);
    }
  }
  g_value_unset(&v);
  gst_structure_take_value(s, "keypoints", &arr);
  return s;
}

static void post_pose_message(GstPoseMetaElement *self, GstBuffer *buf, const GstPoseMeta *meta,
                              const gchar *json_line, const gchar *layout, guint width,
                              guint height) {
  GstPoseMetaElementPrivate *priv = self->priv;
  GstBaseTransform *bt = GST_BASE_TRANSFORM(self);
  const GstClockTime pts = GST_BUFFER_PTS(buf);
  const GstClockTime rt = GST_CLOCK_TIME_IS_VALID(pts)
                              ? gst_segment_to_running_time(&bt->segment, GST_FORMAT_TIME, pts)
                              : GST_CLOCK_TIME_NONE;
  const guint n_people = meta ? gst_pose_meta_get_n_people(meta) : 0;
  GstStructure *s =
      gst_structure_new("pose", "frame", G_TYPE_UINT64, priv->frame, "pts", G_TYPE_UINT64, pts,
                        "running-time", G_TYPE_UINT64, rt, "layout", G_TYPE_STRING,
                        meta ? gst_pose_meta_get_layout_name(meta) : layout, "width", G_TYPE_UINT,
                        meta ? gst_pose_meta_get_width(meta) : width, "height", G_TYPE_UINT,
                        meta ? gst_pose_meta_get_height(meta) : height, "n-people", G_TYPE_UINT,
                        n_people, "json", G_TYPE_STRING, json_line, nullptr);
  GValue list = G_VALUE_INIT;
  gst_value_list_init(&list, n_people);
  for (guint i = 0; i < n_people; ++i) {
    GValue v = G_VALUE_INIT;
    g_value_init(&v, GST_TYPE_STRUCTURE);
    g_value_take_boxed(&v, person_structure(meta, i));
    gst_value_list_append_and_take_value(&list, &v);
  }
  gst_structure_take_value(s, "people", &list);
  gst_element_post_message(GST_ELEMENT(self), gst_message_new_element(GST_OBJECT(self), s));
}

/* --- GstBaseTransform vfuncs, in pipeline order ------------------------------ */

static gboolean gst_pose_meta_element_start(GstBaseTransform *trans) {
  auto *self = GST_POSE_META_ELEMENT(trans);
  GstPoseMetaElementPrivate *priv = self->priv;
  {
    std::lock_guard<std::mutex> guard(priv->lock);
    priv->active = priv->settings;
  }
  priv->frame = 0;
  priv->have_source_frame = false;
  priv->have_info = false;
  priv->input_known = false;
  priv->input_path.clear();
  priv->warned_no_tensor = false;
  priv->clear_imported();
  const Settings &s = priv->active;
  priv->source = s.source;
  if (priv->source.empty()) {
    // Stable across runs of the same launch line: "<pipeline>.<element>".
    auto *top = static_cast<GstObject *>(gst_object_ref(self));
    while (GstObject *parent = gst_object_get_parent(top)) {
      gst_object_unref(top);
      top = parent;
    }
    gchar *top_name = gst_object_get_name(top);
    gchar *own = gst_object_get_name(GST_OBJECT(self));
    priv->source = top == GST_OBJECT(self) ? own : std::string(top_name) + "." + own;
    g_free(own);
    g_free(top_name);
    gst_object_unref(top);
  }
  if (s.mode == GST_POSE_META_MODE_IMPORT) {
    // Import writes metas, so buffers must be writable: no passthrough.
    gst_base_transform_set_passthrough(trans, FALSE);
    if (s.location.empty()) {
      GST_ELEMENT_ERROR(self, RESOURCE, NOT_FOUND, ("No location set for posemeta mode=import"),
                        ("set location to a JSON-lines file or an OpenPose JSON directory"));
      return FALSE;
    }
    return s.format == GST_POSE_META_FORMAT_OPENPOSE ? import_openpose_dir(self, s)
                                                     : import_json_lines(self, s);
  }
  gst_base_transform_set_passthrough(trans, TRUE);
  return open_export(self, s);
}

static gboolean gst_pose_meta_element_set_caps(GstBaseTransform *trans, GstCaps *incaps,
                                               GstCaps * /*outcaps*/) {
  auto *self = GST_POSE_META_ELEMENT(trans);
  GstPoseMetaElementPrivate *priv = self->priv;
  priv->have_info = gst_video_info_from_caps(&priv->info, incaps);
  if (!priv->have_info)
    GST_WARNING_OBJECT(self, "caps without a frame size: %" GST_PTR_FORMAT, incaps);
  return TRUE;
}

static gboolean gst_pose_meta_element_sink_event(GstBaseTransform *trans, GstEvent *event) {
  auto *self = GST_POSE_META_ELEMENT(trans);
  GstPoseMetaElementPrivate *priv = self->priv;
  // Everything written is on disk (or at the broker) before EOS travels on
  // (and reaches the application).
  if (GST_EVENT_TYPE(event) == GST_EVENT_EOS) {
    flush_export(self);
    priv->mqtt->flush();
  }
  // A publish() waiting for room (queue-full=block) lets go on a flushing seek.
  if (GST_EVENT_TYPE(event) == GST_EVENT_FLUSH_START) priv->mqtt->set_cancelled(true);
  if (GST_EVENT_TYPE(event) == GST_EVENT_FLUSH_STOP) priv->mqtt->set_cancelled(false);
  return GST_BASE_TRANSFORM_CLASS(gst_pose_meta_element_parent_class)->sink_event(trans, event);
}

static GstFlowReturn gst_pose_meta_element_transform_ip(GstBaseTransform *trans, GstBuffer *buf) {
  auto *self = GST_POSE_META_ELEMENT(trans);
  GstPoseMetaElementPrivate *priv = self->priv;
  bool post;
  {
    std::lock_guard<std::mutex> guard(priv->lock);
    post = priv->settings.post_messages;
  }
  const guint width = priv->have_info ? GST_VIDEO_INFO_WIDTH(&priv->info) : 0;
  const guint height = priv->have_info ? GST_VIDEO_INFO_HEIGHT(&priv->info) : 0;
  GstPoseMeta *meta = nullptr;

  if (priv->active.mode == GST_POSE_META_MODE_IMPORT) {
    auto it = priv->imported.find(priv->frame);
    if (it != priv->imported.end()) {
      // One meta per buffer: the imported one replaces what was there.
      while (GstPoseMeta *old = gst_buffer_get_pose_meta(buf))
        gst_buffer_remove_meta(buf, reinterpret_cast<GstMeta *>(old));
      gst_buffer_copy_into(buf, it->second, GST_BUFFER_COPY_META, 0, static_cast<gsize>(-1));
      meta = gst_buffer_get_pose_meta(buf);
      if (meta && width > 0 && height > 0) {
        if (gst_pose_meta_get_width(meta) == 0 || gst_pose_meta_get_height(meta) == 0)
          gst_pose_meta_set_frame_size(meta, width, height);
        else if (gst_pose_meta_get_width(meta) != width || gst_pose_meta_get_height(meta) != height)
          gst_pose_meta_scale(meta, width, height);
      }
    }
  } else {
    meta = gst_buffer_get_pose_meta(buf);
  }

  const bool need_json =
      post || (priv->active.mode == GST_POSE_META_MODE_EXPORT && !priv->active.location.empty() &&
               priv->active.format == GST_POSE_META_FORMAT_JSON);
  // The same gst-pose/1 message for files, MQTT and the bus.
  gchar *json_line = need_json
                         ? gst_pose_meta_to_json_message(meta, priv->frame, GST_BUFFER_PTS(buf),
                                                         priv->active.layout.c_str(), width, height,
                                                         priv->source.c_str(), g_get_real_time())
                         : nullptr;
  if (json_line && priv->active.source_frames && GST_BUFFER_OFFSET_IS_VALID(buf)) {
    // Members added at the end of the object (gst-pose/1 only gains members):
    // the source's own counter, and how many of its frames never reached this
    // element since the previous message (0 for the first message).
    const guint64 source_frame = GST_BUFFER_OFFSET(buf);
    const guint64 dropped = priv->have_source_frame && source_frame > priv->last_source_frame
                                ? source_frame - priv->last_source_frame - 1
                                : 0;
    priv->have_source_frame = true;
    priv->last_source_frame = source_frame;
    const size_t n = strlen(json_line);
    if (n > 0 && json_line[n - 1] == '}') {
      json_line[n - 1] = '\0';
      gchar *longer = g_strdup_printf("%s,\"source_frame\":%" G_GUINT64_FORMAT
                                      ",\"dropped\":%" G_GUINT64_FORMAT "}",
                                      json_line, source_frame, dropped);
      g_free(json_line);
      json_line = longer;
    }
  }
  GstFlowReturn ret = GST_FLOW_OK;
  if (priv->active.mode == GST_POSE_META_MODE_EXPORT &&
      priv->active.format == GST_POSE_META_FORMAT_OPENPOSE && !priv->active.location.empty())
    find_input(self);
  if (priv->active.mode == GST_POSE_META_MODE_EXPORT && !write_frame(self, buf, meta, json_line))
    ret = GST_FLOW_ERROR;
  if (ret == GST_FLOW_OK && post)
    post_pose_message(self, buf, meta, json_line, priv->active.layout.c_str(), width, height);
  g_free(json_line);
  ++priv->frame;
  return ret;
}

static gboolean gst_pose_meta_element_stop(GstBaseTransform *trans) {
  auto *self = GST_POSE_META_ELEMENT(trans);
  GstPoseMetaElementPrivate *priv = self->priv;
  bool ok = flush_export(self);
  if (priv->file && !priv->file_is_stdout && fclose(priv->file) != 0 && ok) {
    GST_ELEMENT_ERROR(
        self, RESOURCE, CLOSE,
        ("Could not close \"%s\": %s", priv->active.location.c_str(), g_strerror(errno)),
        (nullptr));
    ok = false;
  }
  priv->file = nullptr;
  priv->file_is_stdout = false;
  priv->clear_imported();
  priv->mqtt->stop();
  return ok;
}

static GstStateChangeReturn gst_pose_meta_element_change_state(GstElement *element,
                                                               GstStateChange transition) {
  GstPoseMetaElementPrivate *priv = GST_POSE_META_ELEMENT(element)->priv;
  // Going down: release a streaming thread waiting for queue room, or the
  // pads could not be deactivated.
  if (transition == GST_STATE_CHANGE_PAUSED_TO_READY) priv->mqtt->set_cancelled(true);
  return GST_ELEMENT_CLASS(gst_pose_meta_element_parent_class)->change_state(element, transition);
}

/* --- GObject --------------------------------------------------------------- */

static void gst_pose_meta_element_set_property(GObject *object, guint prop_id, const GValue *value,
                                               GParamSpec *pspec) {
  GstPoseMetaElementPrivate *priv = GST_POSE_META_ELEMENT(object)->priv;
  std::lock_guard<std::mutex> guard(priv->lock);
  Settings &s = priv->settings;
  switch (prop_id) {
    case PROP_MODE:
      s.mode = static_cast<GstPoseMetaMode>(g_value_get_enum(value));
      break;
    case PROP_FORMAT:
      s.format = static_cast<GstPoseMetaFormat>(g_value_get_enum(value));
      break;
    case PROP_LOCATION: {
      const gchar *loc = g_value_get_string(value);
      s.location = loc ? loc : "";
      break;
    }
    case PROP_POST_MESSAGES:
      s.post_messages = g_value_get_boolean(value);
      break;
    case PROP_LAYOUT: {
      const gchar *l = g_value_get_string(value);
      s.layout = l && *l ? l : DEFAULT_LAYOUT;
      break;
    }
    case PROP_SOURCE:
      s.source = g_value_get_string(value) ? g_value_get_string(value) : "";
      break;
    case PROP_KEYPOINT_SCALE:
      s.keypoint_scale = static_cast<GstPoseKeypointScale>(g_value_get_enum(value));
      break;
    case PROP_PART_CANDIDATES:
      s.part_candidates = g_value_get_boolean(value);
      break;
    case PROP_SOURCE_FRAMES:
      s.source_frames = g_value_get_boolean(value);
      break;
    case PROP_APPEND:
      s.append = g_value_get_boolean(value);
      break;
    default:
      if (prop_id < PROP_MQTT_FIRST ||
          !posemeta_mqtt_set_property(&s.mqtt, prop_id - PROP_MQTT_FIRST, value))
        G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
  }
}

static void gst_pose_meta_element_get_property(GObject *object, guint prop_id, GValue *value,
                                               GParamSpec *pspec) {
  GstPoseMetaElementPrivate *priv = GST_POSE_META_ELEMENT(object)->priv;
  std::lock_guard<std::mutex> guard(priv->lock);
  const Settings &s = priv->settings;
  switch (prop_id) {
    case PROP_MODE:
      g_value_set_enum(value, s.mode);
      break;
    case PROP_FORMAT:
      g_value_set_enum(value, s.format);
      break;
    case PROP_LOCATION:
      g_value_set_string(value, s.location.empty() ? nullptr : s.location.c_str());
      break;
    case PROP_POST_MESSAGES:
      g_value_set_boolean(value, s.post_messages);
      break;
    case PROP_LAYOUT:
      g_value_set_string(value, s.layout.c_str());
      break;
    case PROP_SOURCE:
      g_value_set_string(value, s.source.empty() ? nullptr : s.source.c_str());
      break;
    case PROP_KEYPOINT_SCALE:
      g_value_set_enum(value, s.keypoint_scale);
      break;
    case PROP_PART_CANDIDATES:
      g_value_set_boolean(value, s.part_candidates);
      break;
    case PROP_SOURCE_FRAMES:
      g_value_set_boolean(value, s.source_frames);
      break;
    case PROP_APPEND:
      g_value_set_boolean(value, s.append);
      break;
    default:
      if (prop_id < PROP_MQTT_FIRST ||
          !posemeta_mqtt_get_property(s.mqtt, prop_id - PROP_MQTT_FIRST, value))
        G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
  }
}

static void gst_pose_meta_element_init(GstPoseMetaElement *self) {
  self->priv = new GstPoseMetaElementPrivate(GST_ELEMENT(self));
  gst_base_transform_set_in_place(GST_BASE_TRANSFORM(self), TRUE);
  gst_base_transform_set_passthrough(GST_BASE_TRANSFORM(self), TRUE);
}

static void gst_pose_meta_element_finalize(GObject *object) {
  auto *self = GST_POSE_META_ELEMENT(object);
  delete self->priv;
  self->priv = nullptr;
  G_OBJECT_CLASS(gst_pose_meta_element_parent_class)->finalize(object);
}

static void gst_pose_meta_element_class_init(GstPoseMetaElementClass *klass) {
  GObjectClass *gobject_class = G_OBJECT_CLASS(klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS(klass);

  GST_DEBUG_CATEGORY_INIT(gst_pose_meta_element_debug, "posemeta", 0,
                          "gst-pose metadata export/import");

  gobject_class->set_property = gst_pose_meta_element_set_property;
  gobject_class->get_property = gst_pose_meta_element_get_property;
  gobject_class->finalize = gst_pose_meta_element_finalize;

  g_object_class_install_property(
      gobject_class, PROP_MODE,
      g_param_spec_enum("mode", "Mode",
                        "Export the metadata of each frame, or import it from location",
                        gst_pose_meta_mode_get_type(), DEFAULT_MODE,
                        static_cast<GParamFlags>(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
                                                 GST_PARAM_MUTABLE_READY)));
  g_object_class_install_property(
      gobject_class, PROP_FORMAT,
      g_param_spec_enum(
          "format", "Format",
          "json: gst-pose JSON lines in a file; openpose: OpenPose --write_json files "
          "in a directory",
          gst_pose_meta_format_get_type(), DEFAULT_FORMAT,
          static_cast<GParamFlags>(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
                                   GST_PARAM_MUTABLE_READY)));
  g_object_class_install_property(
      gobject_class, PROP_LOCATION,
      g_param_spec_string("location", "Location",
                          "File (format=json; '-' is stdout on export), directory "
                          "(format=openpose), or on export an MQTT broker and topic "
                          "mqtt://[user[:password]@]host[:port]/topic ({source} in the topic is "
                          "the source property); none: export writes nothing",
                          DEFAULT_LOCATION,
                          static_cast<GParamFlags>(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
                                                   GST_PARAM_MUTABLE_READY)));
  g_object_class_install_property(
      gobject_class, PROP_POST_MESSAGES,
      g_param_spec_boolean("post-messages", "Post messages",
                           "Post a 'pose' element message per frame", DEFAULT_POST_MESSAGES,
                           static_cast<GParamFlags>(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
                                                    GST_PARAM_MUTABLE_PLAYING)));
  g_object_class_install_property(
      gobject_class, PROP_LAYOUT,
      g_param_spec_string("layout", "Layout",
                          "Layout name written for frames without pose metadata", DEFAULT_LAYOUT,
                          static_cast<GParamFlags>(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
                                                   GST_PARAM_MUTABLE_READY)));

  const auto ready = static_cast<GParamFlags>(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
                                              GST_PARAM_MUTABLE_READY);
  g_object_class_install_property(
      gobject_class, PROP_SOURCE,
      g_param_spec_string("source", "Source",
                          "Stream name written as \"source\" in every message and put in the "
                          "topic's {source}; none: \"<pipeline name>.<element name>\"",
                          DEFAULT_SOURCE, ready));
  posemeta_mqtt_install_properties(gobject_class, PROP_MQTT_FIRST, ready);

  g_object_class_install_property(
      gobject_class, PROP_KEYPOINT_SCALE,
      g_param_spec_enum("keypoint-scale", "Keypoint scale",
                        "format=openpose: coordinates in frame pixels, 0..1 or -1..1 (OpenPose's "
                        "--keypoint_scale 0, 3, 4)",
                        gst_pose_meta_keypoint_scale_get_type(), DEFAULT_KEYPOINT_SCALE, ready));
  g_object_class_install_property(
      gobject_class, PROP_PART_CANDIDATES,
      g_param_spec_boolean("part-candidates", "Part candidates",
                           "format=openpose: also write every heatmap peak per part "
                           "(OpenPose's --part_candidates), from posepaf's tensor",
                           DEFAULT_PART_CANDIDATES, ready));
  g_object_class_install_property(
      gobject_class, PROP_SOURCE_FRAMES,
      g_param_spec_boolean("source-frames", "Source frames",
                           "The buffer offset is the source's own frame counter (v4l2src, "
                           "videotestsrc and gst-pose-run set one): each message also gets "
                           "source_frame and dropped, the source's frames that never reached "
                           "posemeta since the previous message",
                           DEFAULT_SOURCE_FRAMES, ready));
  g_object_class_install_property(
      gobject_class, PROP_APPEND,
      g_param_spec_boolean("append", "Append",
                           "format=json to a file: add the lines to the end of the file instead of "
                           "replacing it (a camera rebuilt after a drop keeps one file)",
                           DEFAULT_APPEND, ready));

  gst_element_class_set_static_metadata(
      element_class, "Pose metadata export/import", "Filter/Metadata/Video",
      "Writes GstPoseMeta as JSON lines or OpenPose JSON files and bus messages, or attaches "
      "keypoints read from them",
      "gst-pose developers");
  gst_element_class_add_static_pad_template(element_class, &sink_template);
  gst_element_class_add_static_pad_template(element_class, &src_template);

  element_class->change_state = GST_DEBUG_FUNCPTR(gst_pose_meta_element_change_state);
  trans_class->start = GST_DEBUG_FUNCPTR(gst_pose_meta_element_start);
  trans_class->set_caps = GST_DEBUG_FUNCPTR(gst_pose_meta_element_set_caps);
  trans_class->sink_event = GST_DEBUG_FUNCPTR(gst_pose_meta_element_sink_event);
  trans_class->transform_ip = GST_DEBUG_FUNCPTR(gst_pose_meta_element_transform_ip);
  trans_class->stop = GST_DEBUG_FUNCPTR(gst_pose_meta_element_stop);
  trans_class->transform_ip_on_passthrough = TRUE;

  gst_type_mark_as_plugin_api(gst_pose_meta_mode_get_type(), static_cast<GstPluginAPIFlags>(0));
  gst_type_mark_as_plugin_api(gst_pose_meta_format_get_type(), static_cast<GstPluginAPIFlags>(0));
  gst_type_mark_as_plugin_api(gst_pose_meta_keypoint_scale_get_type(),
                              static_cast<GstPluginAPIFlags>(0));
}
