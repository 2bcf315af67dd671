// The JSON forms of GstPoseMeta: a small writer (see Writer), readers with
// JsonParser, and schema checks that say which member is wrong.
#include "gst/pose/pose_json.h"

#include <json-glib/json-glib.h>

#include <cmath>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "pose/io/json_scan.h"

G_DEFINE_QUARK(gst - pose - json - error - quark, gst_pose_json_error)

namespace {

constexpr const char *kDefaultLayout = "coco-18";
// Every coordinate, confidence and score read must be finite and at most this
// in magnitude: 2^24 is far beyond any frame, every integer up to it is exact
// in a float, and a cast to int (drawing, COCO output) stays defined.
constexpr double kMaxAbsValue = 16777216.0;
// Frame sizes read: 1 .. 2^24 (0 would make every keypoint lie outside).
constexpr gint64 kMaxFrameSide = 16777216;
// OpenPose writes the version as the number 1.3.
constexpr const char *kOpenPoseVersion = "1.3";

// The hand and face sets: their gst-pose/1 member and their OpenPose array,
// in the order OpenPose writes them (face first).
struct KeypointSetMember {
  GstPoseKeypointSet set;
  const char *json;
  const char *openpose;
};
constexpr KeypointSetMember kKeypointSetMembers[] = {
    {GST_POSE_KEYPOINT_SET_FACE, "face", "face_keypoints_2d"},
    {GST_POSE_KEYPOINT_SET_HAND_LEFT, "hand_left", "hand_left_keypoints_2d"},
    {GST_POSE_KEYPOINT_SET_HAND_RIGHT, "hand_right", "hand_right_keypoints_2d"},
};
constexpr const char *kOpenPose3dArrays[] = {"pose_keypoints_3d", "face_keypoints_3d",
                                             "hand_left_keypoints_3d", "hand_right_keypoints_3d"};

struct GObjectDeleter {
  void operator()(gpointer p) const { g_object_unref(p); }
};
template <typename T>
using GObjectPtr = std::unique_ptr<T, GObjectDeleter>;

struct LayoutDeleter {
  void operator()(GstPoseLayout *l) const { gst_pose_layout_unref(l); }
};
using LayoutPtr = std::unique_ptr<GstPoseLayout, LayoutDeleter>;

// Writing is a small serialiser rather than JsonGenerator because the
// generator prints every double with 17 significant digits (a float 1.3078747
// comes out as 1.3078746999999999); here a float is written as the shortest
// decimal that reads back as the same float, so files stay compact and a
// write -> read round trip is exact. Reading uses json-glib.
class Writer {
 public:
  Writer() : s_(g_string_new(nullptr)) {}
  ~Writer() {
    if (s_) g_string_free(s_, TRUE);
  }
  Writer(const Writer &) = delete;
  Writer &operator=(const Writer &) = delete;

  Writer &raw(const char *text) {
    comma();
    g_string_append(s_, text);
    return *this;
  }
  Writer &key(const char *name) {
    comma();
    first_ = true;  // the name itself takes no second comma
    string(name);
    g_string_append_c(s_, ':');
    first_ = true;  // the value that follows needs no comma
    return *this;
  }
  Writer &integer(gint64 v) {
    comma();
    g_string_append_printf(s_, "%" G_GINT64_FORMAT, v);
    return *this;
  }
  Writer &number(float v) {
    comma();
    if (!std::isfinite(v)) v = 0.f;  // JSON has no NaN or infinity
    char buf[32];
    // 9 significant digits always round-trip a float; fewer usually do.
    for (const char *format : {"%.6g", "%.7g", "%.8g", "%.9g"}) {
      g_ascii_formatd(buf, sizeof buf, format, static_cast<double>(v));
      if (static_cast<float>(g_ascii_strtod(buf, nullptr)) == v) break;
    }
    g_string_append(s_, buf);
    return *this;
  }
  Writer &null() {
    comma();
    g_string_append(s_, "null");
    return *this;
  }
  Writer &string(const char *v) {
    comma();
    g_string_append_c(s_, '"');
    for (const char *c = v; *c; ++c) {
      const auto u = static_cast<unsigned char>(*c);
      if (u == '"' || u == '\\') {
        g_string_append_c(s_, '\\');
        g_string_append_c(s_, *c);
      } else if (u < 0x20) {
        g_string_append_printf(s_, "\\u%04x", u);
      } else {
        g_string_append_c(s_, *c);
      }
    }
    g_string_append_c(s_, '"');
    return *this;
  }
  Writer &begin(char bracket) {
    comma();
    g_string_append_c(s_, bracket);
    first_ = true;
    return *this;
  }
  Writer &end(char bracket) {
    g_string_append_c(s_, bracket);
    first_ = false;
    return *this;
  }
  // x, y, c; a missing keypoint is 0, 0, 0 (OpenPose's convention too).
  Writer &keypoint(const GstPoseKeypoint &kp) {
    if (!kp.visible) return integer(0).integer(0).integer(0);
    return number(kp.x).number(kp.y).number(kp.confidence);
  }
  gchar *take() {
    gchar *text = g_string_free(s_, FALSE);
    s_ = nullptr;
    return text;
  }

 private:
  void comma() {
    if (!first_) g_string_append_c(s_, ',');
    first_ = false;
  }
  GString *s_;
  bool first_ = true;
};

// ---- Reading helpers: every failure sets an error naming the member --------

struct Reader {
  guint line = 0;  // 0: not from a JSON-lines file
  GError **error = nullptr;

  bool fail(GstPoseJsonError code, const std::string &what) const {
    if (line > 0)
      g_set_error(error, GST_POSE_JSON_ERROR, code, "line %u: %s", line, what.c_str());
    else
      g_set_error_literal(error, GST_POSE_JSON_ERROR, code, what.c_str());
    return false;
  }

  static bool is_number(JsonNode *node) {
    if (!node || !JSON_NODE_HOLDS_VALUE(node)) return false;
    const GType t = json_node_get_value_type(node);
    return t == G_TYPE_INT64 || t == G_TYPE_DOUBLE;
  }
  static bool is_integer(JsonNode *node) {
    return node && JSON_NODE_HOLDS_VALUE(node) && json_node_get_value_type(node) == G_TYPE_INT64;
  }

  bool number(JsonNode *node, const std::string &name, double *out) const {
    if (!is_number(node))
      return fail(GST_POSE_JSON_ERROR_SCHEMA, "\"" + name + "\" must be a number");
    const double v = json_node_get_double(node);
    if (!std::isfinite(v) || std::fabs(v) > kMaxAbsValue) {
      char shown[G_ASCII_DTOSTR_BUF_SIZE];
      g_ascii_formatd(shown, sizeof shown, "%.9g", v);
      return fail(GST_POSE_JSON_ERROR_SCHEMA, "\"" + name + "\" is " + shown +
                                                  ", outside the range of a pixel coordinate or "
                                                  "score (finite, at most 16777216 in magnitude)");
    }
    *out = v;
    return true;
  }

  bool integer(JsonObject *obj, const char *member, gint64 min, gint64 max, gint64 *out) const {
    JsonNode *node = json_object_get_member(obj, member);
    if (!node)
      return fail(GST_POSE_JSON_ERROR_SCHEMA, std::string("missing member \"") + member + "\"");
    if (!is_integer(node))
      return fail(GST_POSE_JSON_ERROR_SCHEMA, std::string("\"") + member + "\" must be an integer");
    const gint64 v = json_node_get_int(node);
    if (v < min || v > max)
      return fail(GST_POSE_JSON_ERROR_SCHEMA,
                  std::string("\"") + member + "\" is " + std::to_string(v) + ", out of range [" +
                      std::to_string(min) + ", " + std::to_string(max) + "]");
    *out = v;
    return true;
  }

  bool array(JsonNode *node, const std::string &name, JsonArray **out) const {
    if (!node || !JSON_NODE_HOLDS_ARRAY(node))
      return fail(GST_POSE_JSON_ERROR_SCHEMA, "\"" + name + "\" must be an array");
    *out = json_node_get_array(node);
    return true;
  }

  // Parses text into a root object.
  bool parse(const gchar *json, GObjectPtr<JsonParser> &parser, JsonObject **root) const {
    if (!json) return fail(GST_POSE_JSON_ERROR_SYNTAX, "no JSON text");
    // Depth, trailing content and NUL bytes are checked before json-glib sees
    // the text: its parser recurses per nesting level (deep input overflows
    // the stack) and keeps the first of two values without a word.
    const pose::JsonScanResult scan = pose::scan_json_structure(json);
    if (!scan.ok) {
      std::string detail = scan.error;
      // Within one JSON line the line is the file's, given by the caller.
      if (line > 0 && detail.rfind("line 1, ", 0) == 0)
        detail = detail.substr(std::strlen("line 1, "));
      return fail(GST_POSE_JSON_ERROR_SYNTAX, "invalid JSON: " + detail);
    }
    parser.reset(json_parser_new());
    GError *err = nullptr;
    if (!json_parser_load_from_data(parser.get(), json, -1, &err)) {
      // json-glib says "<data>:LINE:COL: Parse error: ..."; keep the column
      // (and the line inside a multi-line document), drop the "<data>".
      std::string detail = err ? err->message : "parse error";
      unsigned l = 0, c = 0;
      int consumed = 0;
      if (std::sscanf(detail.c_str(), "<data>:%u:%u: %n", &l, &c, &consumed) == 2 && consumed > 0) {
        detail = detail.substr(static_cast<size_t>(consumed));
        detail =
            (line > 0 && l <= 1 ? "column " + std::to_string(c)
                                : "line " + std::to_string(l) + ", column " + std::to_string(c)) +
            ": " + detail;
      }
      std::string msg = "invalid JSON: " + detail;
      g_clear_error(&err);
      return fail(GST_POSE_JSON_ERROR_SYNTAX, msg);
    }
    JsonNode *node = json_parser_get_root(parser.get());
    if (!node || !JSON_NODE_HOLDS_OBJECT(node))
      return fail(GST_POSE_JSON_ERROR_SCHEMA, "the top level must be a JSON object");
    *root = json_node_get_object(node);
    return true;
  }
};

// The layout of a gst-pose JSON frame: a built-in name, or a custom one with
// "keypoint_names" (and optionally "pairs").
LayoutPtr read_layout(const Reader &rd, JsonObject *root) {
  JsonNode *node = json_object_get_member(root, "layout");
  if (!node || !JSON_NODE_HOLDS_VALUE(node) || json_node_get_value_type(node) != G_TYPE_STRING) {
    rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "missing or non-string member \"layout\"");
    return nullptr;
  }
  const gchar *name = json_node_get_string(node);
  JsonNode *names_node = json_object_get_member(root, "keypoint_names");
  if (!names_node) {
    LayoutPtr layout(gst_pose_layout_new_from_name(name));
    if (!layout)
      rd.fail(GST_POSE_JSON_ERROR_LAYOUT, std::string("unknown layout \"") + name +
                                              "\" (known: coco-18, body-25, mpi-15; a custom "
                                              "layout needs \"keypoint_names\")");
    return layout;
  }
  JsonArray *names = nullptr;
  if (!rd.array(names_node, "keypoint_names", &names)) return nullptr;
  std::vector<const gchar *> name_ptrs;
  for (guint i = 0; i < json_array_get_length(names); ++i) {
    JsonNode *n = json_array_get_element(names, i);
    if (!JSON_NODE_HOLDS_VALUE(n) || json_node_get_value_type(n) != G_TYPE_STRING) {
      rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "\"keypoint_names\" must hold strings");
      return nullptr;
    }
    name_ptrs.push_back(json_node_get_string(n));
  }
  std::vector<guint> pairs;
  if (JsonNode *pairs_node = json_object_get_member(root, "pairs")) {
    JsonArray *arr = nullptr;
    if (!rd.array(pairs_node, "pairs", &arr)) return nullptr;
    for (guint i = 0; i < json_array_get_length(arr); ++i) {
      JsonNode *p = json_array_get_element(arr, i);
      JsonArray *pa = JSON_NODE_HOLDS_ARRAY(p) ? json_node_get_array(p) : nullptr;
      if (!pa || json_array_get_length(pa) != 2 ||
          !Reader::is_integer(json_array_get_element(pa, 0)) ||
          !Reader::is_integer(json_array_get_element(pa, 1))) {
        rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "\"pairs\" entries must be [a, b] integer pairs");
        return nullptr;
      }
      for (guint j = 0; j < 2; ++j) {
        const gint64 v = json_array_get_int_element(pa, j);
        if (v < 0 || v >= static_cast<gint64>(name_ptrs.size())) {
          rd.fail(GST_POSE_JSON_ERROR_SCHEMA,
                  "\"pairs\" index " + std::to_string(v) + " is out of range [0, " +
                      std::to_string(static_cast<gint64>(name_ptrs.size()) - 1) + "]");
          return nullptr;
        }
        pairs.push_back(static_cast<guint>(v));
      }
    }
  }
  LayoutPtr layout(gst_pose_layout_new_custom(name, name_ptrs.data(),
                                              static_cast<guint>(name_ptrs.size()), pairs.data(),
                                              static_cast<guint>(pairs.size())));
  if (!layout)
    rd.fail(GST_POSE_JSON_ERROR_LAYOUT, "invalid custom layout (empty name or no keypoints)");
  return layout;
}

// Keypoints of one person: n arrays [x, y, c].
bool read_keypoints(const Reader &rd, JsonNode *node, guint person, guint n,
                    std::vector<GstPoseKeypoint> *out, const char *member = "keypoints") {
  const std::string where = "people[" + std::to_string(person) + "]." + member;
  JsonArray *arr = nullptr;
  if (!rd.array(node, where, &arr)) return false;
  if (json_array_get_length(arr) != n)
    return rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "\"" + where + "\" has " +
                                                   std::to_string(json_array_get_length(arr)) +
                                                   " entries, the layout has " + std::to_string(n));
  out->assign(n, GstPoseKeypoint{0.f, 0.f, 0.f, FALSE});
  for (guint k = 0; k < n; ++k) {
    const std::string kw = where + "[" + std::to_string(k) + "]";
    JsonArray *kp = nullptr;
    if (!rd.array(json_array_get_element(arr, k), kw, &kp)) return false;
    if (json_array_get_length(kp) != 3)
      return rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "\"" + kw + "\" must be [x, y, c]");
    double v[3];
    for (guint j = 0; j < 3; ++j)
      if (!rd.number(json_array_get_element(kp, j), kw + "[" + std::to_string(j) + "]", &v[j]))
        return false;
    GstPoseKeypoint &dst = (*out)[k];
    // Confidence 0 means missing, as in OpenPose's files (and one that is 0
    // as a float, such as 1e-50, too: it would write back as missing).
    if (static_cast<gfloat>(v[2]) > 0.f) {
      dst.x = static_cast<gfloat>(v[0]);
      dst.y = static_cast<gfloat>(v[1]);
      dst.confidence = static_cast<gfloat>(v[2]);
      dst.visible = TRUE;
    }
  }
  return true;
}

}  // namespace

namespace {

// The members of a frame after "{" (and after the message envelope, if any).
void write_frame(Writer &w, const GstPoseMeta *meta, guint64 frame, GstClockTime pts,
                 const gchar *layout_name, guint width, guint height) {
  w.key("frame").integer(static_cast<gint64>(frame));
  w.key("pts");
  if (GST_CLOCK_TIME_IS_VALID(pts))
    w.integer(static_cast<gint64>(pts));
  else
    w.null();
  w.key("width").integer(meta ? gst_pose_meta_get_width(meta) : width);
  w.key("height").integer(meta ? gst_pose_meta_get_height(meta) : height);
  w.key("layout").string(meta ? gst_pose_meta_get_layout_name(meta)
                              : (layout_name ? layout_name : kDefaultLayout));
  if (meta && !gst_pose_layout_get_model_type(gst_pose_meta_get_layout(meta), nullptr)) {
    // A custom layout travels with the data, so a reader can rebuild it.
    w.key("keypoint_names").begin('[');
    for (guint k = 0; k < gst_pose_meta_get_n_keypoints(meta); ++k)
      w.string(gst_pose_meta_get_keypoint_name(meta, k));
    w.end(']');
    w.key("pairs").begin('[');
    for (guint i = 0; i < gst_pose_meta_get_n_pairs(meta); ++i) {
      guint a = 0, b = 0;
      gst_pose_meta_get_pair(meta, i, &a, &b);
      w.begin('[').integer(a).integer(b).end(']');
    }
    w.end(']');
  }
  w.key("people").begin('[');
  const guint n_people = meta ? gst_pose_meta_get_n_people(meta) : 0;
  for (guint p = 0; p < n_people; ++p) {
    w.begin('{');
    w.key("id").integer(gst_pose_meta_get_person_id(meta, p));
    w.key("score").number(gst_pose_meta_get_person_score(meta, p));
    gfloat box[4] = {0, 0, 0, 0};
    gst_pose_meta_get_person_bbox(meta, p, &box[0], &box[1], &box[2], &box[3]);
    w.key("bbox").begin('[');
    for (gfloat v : box) w.number(v);
    w.end(']');
    w.key("keypoints").begin('[');
    guint n = 0;
    const GstPoseKeypoint *kps = gst_pose_meta_get_keypoints(meta, p, &n);
    for (guint k = 0; k < n; ++k) w.begin('[').keypoint(kps[k]).end(']');
    w.end(']');
    // Written only when set, so untracked output keeps its old form.
    if (gst_pose_meta_get_person_predicted(meta, p)) w.key("predicted").raw("true");
    guint n_raw = 0;
    if (const GstPoseKeypoint *raw = gst_pose_meta_get_raw_keypoints(meta, p, &n_raw)) {
      w.key("raw_keypoints").begin('[');
      for (guint k = 0; k < n_raw; ++k) w.begin('[').keypoint(raw[k]).end(']');
      w.end(']');
    }
    // Hands and face: only where found (posehand, poseface), so output
    // without them keeps its old form.
    for (const KeypointSetMember &m : kKeypointSetMembers) {
      guint n_set = 0;
      const GstPoseKeypoint *set = gst_pose_meta_get_person_keypoint_set(meta, p, m.set, &n_set);
      if (!set) continue;
      w.key(m.json).begin('[');
      for (guint k = 0; k < n_set; ++k) w.begin('[').keypoint(set[k]).end(']');
      w.end(']');
    }
    w.end('}');
  }
  w.end(']');
}

}  // namespace

gchar *gst_pose_meta_to_json(const GstPoseMeta *meta, guint64 frame, GstClockTime pts,
                             const gchar *layout_name, guint width, guint height) {
  Writer w;
  w.begin('{');
  write_frame(w, meta, frame, pts, layout_name, width, height);
  w.end('}');
  return w.take();
}

gchar *gst_pose_meta_to_json_message(const GstPoseMeta *meta, guint64 frame, GstClockTime pts,
                                     const gchar *layout_name, guint width, guint height,
                                     const gchar *source, gint64 wall_time_us) {
  Writer w;
  w.begin('{');
  w.key("schema").string(GST_POSE_JSON_SCHEMA);
  w.key("source").string(source ? source : "");
  // ISO 8601 UTC with milliseconds, e.g. 2026-12-15T08:49:36.123Z.
  GDateTime *utc = g_date_time_new_from_unix_utc(wall_time_us / G_USEC_PER_SEC);
  gchar *seconds =
      utc ? g_date_time_format(utc, "%Y-%m-%dT%H:%M:%S") : g_strdup("1970-01-01T00:00:00");
  gchar *stamp = g_strdup_printf("%s.%03dZ", seconds,
                                 static_cast<int>((wall_time_us % G_USEC_PER_SEC) / 1000));
  w.key("timestamp").string(stamp);
  g_free(stamp);
  g_free(seconds);
  if (utc) g_date_time_unref(utc);
  write_frame(w, meta, frame, pts, layout_name, width, height);
  w.end('}');
  return w.take();
}

GstPoseMeta *gst_buffer_add_pose_meta_from_json(GstBuffer *buffer, const gchar *json, guint line,
                                                guint64 *frame, GstClockTime *pts, GError **error) {
  g_return_val_if_fail(GST_IS_BUFFER(buffer), nullptr);
  Reader rd{line, error};
  GObjectPtr<JsonParser> parser;
  JsonObject *root = nullptr;
  if (!rd.parse(json, parser, &root)) return nullptr;
  // Lines without "schema" (written before gst-pose/1) read the same way; a
  // later incompatible schema has another name and is refused.
  if (JsonNode *schema = json_object_get_member(root, "schema")) {
    if (!JSON_NODE_HOLDS_VALUE(schema) || json_node_get_value_type(schema) != G_TYPE_STRING) {
      rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "\"schema\" must be a string");
      return nullptr;
    }
    if (g_strcmp0(json_node_get_string(schema), GST_POSE_JSON_SCHEMA) != 0) {
      rd.fail(GST_POSE_JSON_ERROR_SCHEMA, std::string("schema \"") + json_node_get_string(schema) +
                                              "\" is not " GST_POSE_JSON_SCHEMA
                                              ", the one this reader knows");
      return nullptr;
    }
  }

  gint64 frame_v = 0, width = 0, height = 0;
  if (!rd.integer(root, "frame", 0, G_MAXINT64, &frame_v)) return nullptr;
  if (!rd.integer(root, "width", 1, kMaxFrameSide, &width)) return nullptr;
  if (!rd.integer(root, "height", 1, kMaxFrameSide, &height)) return nullptr;
  GstClockTime pts_v = GST_CLOCK_TIME_NONE;
  JsonNode *pts_node = json_object_get_member(root, "pts");
  if (pts_node && !JSON_NODE_HOLDS_NULL(pts_node)) {
    gint64 v = 0;
    if (!rd.integer(root, "pts", -1, G_MAXINT64, &v)) return nullptr;
    if (v >= 0) pts_v = static_cast<GstClockTime>(v);
  }
  LayoutPtr layout = read_layout(rd, root);
  if (!layout) return nullptr;
  JsonArray *people = nullptr;
  if (!rd.array(json_object_get_member(root, "people"), "people", &people)) return nullptr;

  // Everything is checked before the meta is added, so a bad line leaves the
  // buffer untouched.
  struct PersonIn {
    gint64 id = -1;
    double score = 0;
    bool has_box = false;
    double box[4] = {0, 0, 0, 0};
    std::vector<GstPoseKeypoint> kps;
    bool predicted = false;
    std::vector<GstPoseKeypoint> raw;
    std::vector<GstPoseKeypoint> sets[3];
  };
  const guint n_kp = gst_pose_layout_get_n_keypoints(layout.get());
  std::vector<PersonIn> in(json_array_get_length(people));
  for (guint p = 0; p < in.size(); ++p) {
    const std::string where = "people[" + std::to_string(p) + "]";
    JsonNode *pn = json_array_get_element(people, p);
    if (!JSON_NODE_HOLDS_OBJECT(pn)) {
      rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "\"" + where + "\" must be an object");
      return nullptr;
    }
    JsonObject *po = json_node_get_object(pn);
    if (json_object_has_member(po, "id") && !rd.integer(po, "id", G_MININT, G_MAXINT, &in[p].id))
      return nullptr;
    if (JsonNode *s = json_object_get_member(po, "score"))
      if (!rd.number(s, where + ".score", &in[p].score)) return nullptr;
    if (JsonNode *bn = json_object_get_member(po, "bbox")) {
      JsonArray *ba = nullptr;
      if (!rd.array(bn, where + ".bbox", &ba)) return nullptr;
      if (json_array_get_length(ba) != 4) {
        rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "\"" + where + ".bbox\" must be [x, y, w, h]");
        return nullptr;
      }
      for (guint j = 0; j < 4; ++j)
        if (!rd.number(json_array_get_element(ba, j), where + ".bbox[" + std::to_string(j) + "]",
                       &in[p].box[j]))
          return nullptr;
      if (in[p].box[2] < 0 || in[p].box[3] < 0) {
        rd.fail(GST_POSE_JSON_ERROR_SCHEMA,
                "\"" + where + ".bbox\" has a negative width or height");
        return nullptr;
      }
      in[p].has_box = true;
    }
    if (!read_keypoints(rd, json_object_get_member(po, "keypoints"), p, n_kp, &in[p].kps))
      return nullptr;
    if (JsonNode *pr = json_object_get_member(po, "predicted")) {
      if (!JSON_NODE_HOLDS_VALUE(pr) || json_node_get_value_type(pr) != G_TYPE_BOOLEAN) {
        rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "\"" + where + ".predicted\" must be true or false");
        return nullptr;
      }
      in[p].predicted = json_node_get_boolean(pr);
    }
    if (JsonNode *raw = json_object_get_member(po, "raw_keypoints"))
      if (!read_keypoints(rd, raw, p, n_kp, &in[p].raw, "raw_keypoints")) return nullptr;
    for (const KeypointSetMember &m : kKeypointSetMembers)
      if (JsonNode *sn = json_object_get_member(po, m.json))
        if (!read_keypoints(rd, sn, p, gst_pose_keypoint_set_get_n_keypoints(m.set),
                            &in[p].sets[m.set], m.json))
          return nullptr;
  }

  GstPoseMeta *meta = gst_buffer_add_pose_meta(buffer, layout.get(), static_cast<guint>(width),
                                               static_cast<guint>(height));
  if (!meta) {
    rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "could not add the meta to the buffer");
    return nullptr;
  }
  for (const PersonIn &pi : in) {
    const guint idx =
        gst_pose_meta_add_person(meta, static_cast<gint>(pi.id), static_cast<gfloat>(pi.score));
    gst_pose_meta_set_keypoints(meta, idx, pi.kps.data(), n_kp);
    gst_pose_meta_set_person_predicted(meta, idx, pi.predicted);
    if (!pi.raw.empty()) gst_pose_meta_set_raw_keypoints(meta, idx, pi.raw.data(), n_kp);
    for (const KeypointSetMember &m : kKeypointSetMembers)
      if (!pi.sets[m.set].empty())
        gst_pose_meta_set_person_keypoint_set(meta, idx, m.set, pi.sets[m.set].data(),
                                              static_cast<guint>(pi.sets[m.set].size()));
    if (pi.has_box)
      gst_pose_meta_set_person_bbox(meta, idx, static_cast<gfloat>(pi.box[0]),
                                    static_cast<gfloat>(pi.box[1]), static_cast<gfloat>(pi.box[2]),
                                    static_cast<gfloat>(pi.box[3]));
    else
      gst_pose_meta_update_person_bbox(meta, idx);
  }
  if (frame) *frame = static_cast<guint64>(frame_v);
  if (pts) *pts = pts_v;
  return meta;
}

gchar *gst_pose_meta_to_openpose_json(const GstPoseMeta *meta) {
  return gst_pose_meta_to_openpose_json_full(meta, GST_POSE_KEYPOINT_SCALE_PIXELS, 0, 0, nullptr,
                                             nullptr, 0);
}

gchar *gst_pose_meta_to_openpose_json_full(const GstPoseMeta *meta, GstPoseKeypointScale scale,
                                           guint width, guint height, const gfloat *candidates,
                                           const guint *counts, guint n_parts) {
  if (meta) {
    width = gst_pose_meta_get_width(meta);
    height = gst_pose_meta_get_height(meta);
  }
  // OpenPose's --keypoint_scale 3 and 4: pixel centres 0 and W - 1 map to the
  // ends of the range.
  const float sx = width > 1 ? 1.f / static_cast<float>(width - 1) : 1.f;
  const float sy = height > 1 ? 1.f / static_cast<float>(height - 1) : 1.f;
  auto point = [&](Writer &w, float x, float y, float c) {
    switch (scale) {
      case GST_POSE_KEYPOINT_SCALE_ZERO_TO_ONE:
        x *= sx;
        y *= sy;
        break;
      case GST_POSE_KEYPOINT_SCALE_PLUS_MINUS_ONE:
        x = 2.f * x * sx - 1.f;
        y = 2.f * y * sy - 1.f;
        break;
      default:
        break;
    }
    w.number(x).number(y).number(c);
  };
  Writer w;
  w.begin('{');
  w.key("version").raw(kOpenPoseVersion);
  w.key("people").begin('[');
  const guint n_people = meta ? gst_pose_meta_get_n_people(meta) : 0;
  bool set_in_frame[3] = {false, false, false};
  for (guint p = 0; p < n_people; ++p)
    for (const KeypointSetMember &m : kKeypointSetMembers)
      if (gst_pose_meta_get_person_keypoint_set(meta, p, m.set, nullptr))
        set_in_frame[m.set] = true;
  for (guint p = 0; p < n_people; ++p) {
    w.begin('{');
    w.key("person_id").begin('[').integer(gst_pose_meta_get_person_id(meta, p)).end(']');
    w.key("pose_keypoints_2d").begin('[');
    guint n = 0;
    const GstPoseKeypoint *kps = gst_pose_meta_get_keypoints(meta, p, &n);
    for (guint k = 0; k < n; ++k) {
      if (kps[k].visible)
        point(w, kps[k].x, kps[k].y, kps[k].confidence);
      else
        w.keypoint(kps[k]);  // 0, 0, 0 in every scale
    }
    w.end(']');
    // OpenPose with --face or --hand writes every person's array at full
    // length, 0,0,0 for a part not found, and [] with the module off. A set
    // any person of the frame has counts as its module being on.
    for (const KeypointSetMember &m : kKeypointSetMembers) {
      w.key(m.openpose).begin('[');
      guint n_set = 0;
      const GstPoseKeypoint *set = gst_pose_meta_get_person_keypoint_set(meta, p, m.set, &n_set);
      if (set) {
        for (guint k = 0; k < n_set; ++k) {
          if (set[k].visible)
            point(w, set[k].x, set[k].y, set[k].confidence);
          else
            w.keypoint(set[k]);
        }
      } else if (set_in_frame[m.set]) {
        for (guint k = 0; k < gst_pose_keypoint_set_get_n_keypoints(m.set); ++k)
          w.integer(0).integer(0).integer(0);
      }
      w.end(']');
    }
    for (const char *name : kOpenPose3dArrays) w.key(name).begin('[').end(']');
    w.end('}');
  }
  w.end(']');
  if (n_parts > 0 && counts) {
    w.key("part_candidates").begin('[').begin('{');
    const gfloat *c = candidates;
    for (guint part = 0; part < n_parts; ++part) {
      w.key(std::to_string(part).c_str()).begin('[');
      for (guint i = 0; i < counts[part]; ++i, c += 3) point(w, c[0], c[1], c[2]);
      w.end(']');
    }
    w.end('}').end(']');
  }
  w.end('}');
  return w.take();
}

// About 150 lines: one strict walk over an OpenPose document, member by member
// in the order they are checked, so the first fault is the error reported.
GstPoseMeta *gst_buffer_add_pose_meta_from_openpose_json(GstBuffer *buffer, const gchar *json,
                                                         const gchar *layout_name, guint width,
                                                         guint height, GError **error) {
  g_return_val_if_fail(GST_IS_BUFFER(buffer), nullptr);
  Reader rd{0, error};
  GObjectPtr<JsonParser> parser;
  JsonObject *root = nullptr;
  if (!rd.parse(json, parser, &root)) return nullptr;
  JsonArray *people = nullptr;
  if (!rd.array(json_object_get_member(root, "people"), "people", &people)) return nullptr;

  struct PersonIn {
    gint id = -1;
    std::vector<double> flat;
    std::vector<double> sets[3];  // face, hands: empty or n * 3 values
  };
  std::vector<PersonIn> in(json_array_get_length(people));
  for (guint p = 0; p < in.size(); ++p) {
    const std::string where = "people[" + std::to_string(p) + "]";
    JsonNode *pn = json_array_get_element(people, p);
    if (!JSON_NODE_HOLDS_OBJECT(pn)) {
      rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "\"" + where + "\" must be an object");
      return nullptr;
    }
    JsonObject *po = json_node_get_object(pn);
    if (JsonNode *idn = json_object_get_member(po, "person_id")) {
      // OpenPose writes [-1]; a bare integer is accepted too.
      JsonNode *v = idn;
      if (JSON_NODE_HOLDS_ARRAY(idn)) {
        JsonArray *ia = json_node_get_array(idn);
        v = json_array_get_length(ia) > 0 ? json_array_get_element(ia, 0) : nullptr;
      }
      if (v && !Reader::is_integer(v)) {
        rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "\"" + where + ".person_id\" must be [integer]");
        return nullptr;
      }
      if (v) {
        const gint64 id = json_node_get_int(v);
        // -1 is OpenPose's "no id"; anything outside a gint would wrap.
        if (id < -1 || id > G_MAXINT) {
          rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "\"" + where + ".person_id\" is " +
                                                  std::to_string(id) + ", out of range [-1, " +
                                                  std::to_string(G_MAXINT) + "]");
          return nullptr;
        }
        in[p].id = static_cast<gint>(id);
      }
    }
    JsonArray *kp = nullptr;
    if (!rd.array(json_object_get_member(po, "pose_keypoints_2d"), where + ".pose_keypoints_2d",
                  &kp))
      return nullptr;
    const guint len = json_array_get_length(kp);
    if (len % 3 != 0) {
      rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "\"" + where + ".pose_keypoints_2d\" length " +
                                              std::to_string(len) + " is not a multiple of 3");
      return nullptr;
    }
    in[p].flat.resize(len);
    for (guint j = 0; j < len; ++j)
      if (!rd.number(json_array_get_element(kp, j),
                     where + ".pose_keypoints_2d[" + std::to_string(j) + "]", &in[p].flat[j]))
        return nullptr;
    // Face and hands: [] (module off) or the set's full length.
    for (const KeypointSetMember &m : kKeypointSetMembers) {
      JsonNode *sn = json_object_get_member(po, m.openpose);
      if (!sn) continue;
      const std::string member = where + "." + m.openpose;
      JsonArray *sa = nullptr;
      if (!rd.array(sn, member, &sa)) return nullptr;
      const guint slen = json_array_get_length(sa);
      const guint want = 3 * gst_pose_keypoint_set_get_n_keypoints(m.set);
      if (slen == 0) continue;
      if (slen != want) {
        rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "\"" + member + "\" has " + std::to_string(slen) +
                                                " values, not 0 or " + std::to_string(want));
        return nullptr;
      }
      in[p].sets[m.set].resize(slen);
      for (guint j = 0; j < slen; ++j)
        if (!rd.number(json_array_get_element(sa, j), member + "[" + std::to_string(j) + "]",
                       &in[p].sets[m.set][j]))
          return nullptr;
    }
  }

  LayoutPtr layout;
  if (layout_name) {
    layout.reset(gst_pose_layout_new_from_name(layout_name));
    if (!layout) {
      rd.fail(GST_POSE_JSON_ERROR_LAYOUT, std::string("unknown layout \"") + layout_name + "\"");
      return nullptr;
    }
  } else {
    // OpenPose does not name its model; the keypoint count does (18, 25, 15
    // are distinct). With no people, COCO-18 is as good as any.
    const size_t n = in.empty() ? 18 : in[0].flat.size() / 3;
    const char *name = n == 18 ? "coco-18" : n == 25 ? "body-25" : n == 15 ? "mpi-15" : nullptr;
    if (!name) {
      rd.fail(GST_POSE_JSON_ERROR_LAYOUT,
              std::to_string(n) + " keypoints per person fit no layout (18, 25 or 15)");
      return nullptr;
    }
    layout.reset(gst_pose_layout_new_from_name(name));
  }
  const guint n_kp = gst_pose_layout_get_n_keypoints(layout.get());
  for (guint p = 0; p < in.size(); ++p) {
    if (in[p].flat.size() != n_kp * 3u) {
      rd.fail(GST_POSE_JSON_ERROR_SCHEMA,
              "people[" + std::to_string(p) + "] has " + std::to_string(in[p].flat.size() / 3) +
                  " keypoints, layout " + gst_pose_layout_get_name(layout.get()) + " has " +
                  std::to_string(n_kp));
      return nullptr;
    }
  }

  GstPoseMeta *meta = gst_buffer_add_pose_meta(buffer, layout.get(), width, height);
  if (!meta) {
    rd.fail(GST_POSE_JSON_ERROR_SCHEMA, "could not add the meta to the buffer");
    return nullptr;
  }
  for (const PersonIn &pi : in) {
    std::vector<GstPoseKeypoint> kps(n_kp, GstPoseKeypoint{0.f, 0.f, 0.f, FALSE});
    double sum = 0;
    int visible = 0;
    for (guint k = 0; k < n_kp; ++k) {
      const double c = pi.flat[3 * k + 2];
      if (!(static_cast<gfloat>(c) > 0.f)) continue;
      kps[k] =
          GstPoseKeypoint{static_cast<gfloat>(pi.flat[3 * k]),
                          static_cast<gfloat>(pi.flat[3 * k + 1]), static_cast<gfloat>(c), TRUE};
      sum += c;
      ++visible;
    }
    const guint idx = gst_pose_meta_add_person(
        meta, pi.id, visible > 0 ? static_cast<gfloat>(sum / visible) : 0.f);
    gst_pose_meta_set_keypoints(meta, idx, kps.data(), n_kp);
    gst_pose_meta_update_person_bbox(meta, idx);
    for (const KeypointSetMember &m : kKeypointSetMembers) {
      const std::vector<double> &flat = pi.sets[m.set];
      std::vector<GstPoseKeypoint> set(flat.size() / 3, GstPoseKeypoint{0.f, 0.f, 0.f, FALSE});
      bool any = false;
      for (size_t k = 0; k < set.size(); ++k) {
        const double c = flat[3 * k + 2];
        if (!(static_cast<gfloat>(c) > 0.f)) continue;
        set[k] =
            GstPoseKeypoint{static_cast<gfloat>(flat[3 * k]), static_cast<gfloat>(flat[3 * k + 1]),
                            static_cast<gfloat>(c), TRUE};
        any = true;
      }
      // All zeros: OpenPose's "module on, not found", which is no set here.
      if (any)
        gst_pose_meta_set_person_keypoint_set(meta, idx, m.set, set.data(),
                                              static_cast<guint>(set.size()));
    }
  }
  return meta;
}

gchar *gst_pose_openpose_json_filename(guint64 frame) {
  return g_strdup_printf("%012" G_GUINT64_FORMAT "_keypoints.json", frame);
}

gchar *gst_pose_openpose_json_filename_for_input(const gchar *input, gboolean is_image,
                                                 guint64 frame) {
  if (!input || !*input) return gst_pose_openpose_json_filename(frame);
  gchar *base = g_path_get_basename(input);
  if (gchar *dot = strrchr(base, '.'); dot && dot != base) *dot = '\0';
  gchar *name = is_image
                    ? g_strdup_printf("%s_keypoints.json", base)
                    : g_strdup_printf("%s_%012" G_GUINT64_FORMAT "_keypoints.json", base, frame);
  g_free(base);
  return name;
}
