// gst-pose-eval: runs every image of a COCO keypoint annotation file through
// the real gst-pose elements (posepaf, poseparse), writes COCO keypoint
// results and prints pycocotools' ten keypoint numbers, then "AP=<value>".
//
//   gst-pose-eval --annotations A.json --images DIR --results OUT.json
//       [--model NAME] [--model-file F] [--model-config C] [--net-width W] [--net-height H]
//       [--scale-number N] [--scale-gap G] [--set PROPERTY=VALUE ...]
//       [--variant NAME:PROPERTY=VALUE[,PROPERTY=VALUE...] ...]
//   gst-pose-eval --annotations A.json --results R.json --evaluate-only
//
// One pipeline serves all images (the model loads once):
//   appsrc (one JPEG file per buffer) ! jpegdec ! videoconvert ! posepaf
//     ! tee ! queue ! poseparse ! appsink  (the results of OUT.json)
//           ! queue ! poseparse ! appsink  (one branch per --variant)
// --pipeline-per-image builds it anew for every image instead. A variant is a
// poseparse with other settings on the same network output, so a sweep of
// post-processing settings costs one network run per image.
//
// Each GstPoseMeta becomes COCO results: keypoints mapped to COCO-17 from the
// model's layout by name (tools/coco_mapping.h), x = y = c = 0 for a missing
// keypoint, keypoint score = confidence, and as person score OpenPose's
// (sum of part and limb scores) / (parts + limbs of the model, 37 for COCO-18),
// which is what OpenPose writes for COCO (docs/ACCURACY.md); --person-score
// mean writes poseparse's per-part mean instead. Progress goes to stderr.
//
// Exit status: 0 on success, 1 when a pipeline fails, 2 for bad arguments or
// input files (a missing image, a malformed annotation file).
#include <gst/app/app.h>
#include <gst/gst.h>
#include <gst/pose/pose_meta.h>

#include <chrono>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
// After <cstdio>: jpeglib.h uses FILE without including it.
#include <jpeglib.h>
#include <memory>
#include <string>
#include <vector>

#include "coco_eval.h"
#include "coco_mapping.h"
#include "gst_pose_config.h"
#include "pose/io/regular_file.h"

namespace {

using pose::eval::Detection;
using pose::eval::kCocoKeypoints;

constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;
// Upper bound for one image (model load + forward passes); a pipeline that
// produces nothing within it is reported, not waited on forever.
constexpr gint64 kImageTimeoutUs = 300 * G_USEC_PER_SEC;

struct Options {
  gchar *annotations = nullptr;
  gchar *images = nullptr;
  gchar *results = nullptr;
  gchar *model = nullptr;  // posepaf's model preset (default, fast, accurate, ...)
  gchar *model_file = nullptr;
  gchar *model_config = nullptr;
  gint net_width = 0;  // 0: not given (the element's default)
  gint net_height = 0;
  gint scale_number = 0;
  gdouble scale_gap = 0;
  gchar **sets = nullptr;
  gchar **variants = nullptr;
  gboolean evaluate_only = FALSE;
  gboolean per_image = FALSE;
  gboolean quiet = FALSE;
  gint limit = 0;
  gchar *person_score = nullptr;  // "openpose" (default) or "mean"
  ~Options() {
    g_free(annotations);
    g_free(images);
    g_free(results);
    g_free(model);
    g_free(model_file);
    g_free(model_config);
    g_strfreev(sets);
    g_strfreev(variants);
    g_free(person_score);
  }
};

struct Setting {
  std::string name;
  std::string value;
};

struct Variant {
  std::string name;               // "" for the main results
  std::vector<Setting> settings;  // poseparse properties of this branch
};

enum class PersonScore { kOpenPose, kMean };

// Sets a property from its string form; false with a message if the value
// does not parse for the property's type.
bool set_from_string(GstElement *element, GParamSpec *pspec, const std::string &value,
                     std::string *error) {
  GValue v = G_VALUE_INIT;
  g_value_init(&v, G_PARAM_SPEC_VALUE_TYPE(pspec));
  if (!gst_value_deserialize(&v, value.c_str())) {
    g_value_unset(&v);
    *error = "invalid value '" + value + "' for property '" + pspec->name + "' of " +
             G_OBJECT_TYPE_NAME(element) + " (type " + g_type_name(G_PARAM_SPEC_VALUE_TYPE(pspec)) +
             ")";
    return false;
  }
  g_object_set_property(G_OBJECT(element), pspec->name, &v);
  g_value_unset(&v);
  return true;
}

GParamSpec *writable_property(GstElement *e, const std::string &name) {
  GParamSpec *pspec = g_object_class_find_property(G_OBJECT_GET_CLASS(e), name.c_str());
  return pspec && (pspec->flags & G_PARAM_WRITABLE) ? pspec : nullptr;
}

// The --set rule: the property goes to whichever of posepaf and the
// poseparse elements has it (all that do); an error if none has it.
bool apply_settings(GstElement *paf, const std::vector<GstElement *> &parses,
                    const std::vector<Setting> &settings, std::string *error) {
  for (const Setting &s : settings) {
    bool found = false;
    std::vector<GstElement *> targets = {paf};
    targets.insert(targets.end(), parses.begin(), parses.end());
    for (GstElement *e : targets) {
      GParamSpec *pspec = writable_property(e, s.name);
      if (pspec == nullptr) continue;
      found = true;
      if (!set_from_string(e, pspec, s.value, error)) return false;
    }
    if (!found) {
      *error = "neither posepaf nor poseparse has a writable property '" + s.name +
               "' (see gst-inspect-1.0 posepaf / poseparse)";
      return false;
    }
  }
  return true;
}

// A variant's settings belong to its own poseparse only.
bool apply_variant(GstElement *parse, const Variant &v, std::string *error) {
  for (const Setting &s : v.settings) {
    GParamSpec *pspec = writable_property(parse, s.name);
    if (pspec == nullptr) {
      *error = "variant '" + v.name + "': poseparse has no writable property '" + s.name +
               "' (a variant can only change poseparse settings)";
      return false;
    }
    if (!set_from_string(parse, pspec, s.value, error)) return false;
  }
  return true;
}

GstElement *make(const char *factory, std::string *error) {
  GstElement *e = gst_element_factory_make(factory, nullptr);
  if (e == nullptr)
    *error = std::string("GStreamer element '") + factory +
             "' not found (is GST_PLUGIN_PATH set to the gst-pose plugin's folder?)";
  return e;
}

// The decoder and the caps appsrc announces for an image file.
bool decoder_for(const std::string &path, const char **decoder, const char **caps) {
  gchar *lower = g_ascii_strdown(path.c_str(), -1);
  bool ok = true;
  if (g_str_has_suffix(lower, ".jpg") || g_str_has_suffix(lower, ".jpeg")) {
    *decoder = "jpegdec";
    *caps = "image/jpeg,parsed=(boolean)true";
  } else if (g_str_has_suffix(lower, ".png")) {
    *decoder = "pngdec";
    *caps = "image/png,parsed=(boolean)true";
  } else {
    ok = false;
  }
  g_free(lower);
  return ok;
}

std::string check_jpeg_decodes(const guint8 *data, gsize size);

// A check that an image file is whole before it is decoded: jpegdec
// decodes a truncated JPEG into a grey-filled frame with only a warning, and
// drops a text file named .jpg with a warning (no frame at all). A JPEG starts
// with SOI (FF D8 FF) and ends with EOI (FF D9, possibly followed by padding
// bytes some writers add), and then libjpeg must decode every scanline without
// a warning (check_jpeg_decodes); a PNG starts with its 8-byte signature and
// ends with the IEND chunk. Returns an empty string if whole, else why not.
std::string check_image_bytes(const std::string &decoder, const guint8 *data, gsize size) {
  if (decoder == "jpegdec") {
    if (size < 4 || data[0] != 0xFF || data[1] != 0xD8 || data[2] != 0xFF)
      return "not a JPEG file (no JPEG start-of-image marker)";
    gsize end = size;
    // Tolerate a little padding (zeros or line ends) after the EOI marker.
    while (end > 2 && size - end < 64 &&
           (data[end - 1] == 0 || data[end - 1] == '\n' || data[end - 1] == '\r'))
      --end;
    if (data[end - 2] != 0xFF || data[end - 1] != 0xD9)
      return "truncated JPEG (no end-of-image marker at the end of the file)";
    // The markers are only the start: the decoder says whether the data
    // between them is whole.
    return check_jpeg_decodes(data, size);
  }
  static const guint8 kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  static const guint8 kPngIend[8] = {'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  if (size < 8 + 12 || std::memcmp(data, kPngSignature, 8) != 0)
    return "not a PNG file (no PNG signature)";
  if (std::memcmp(data + size - 8, kPngIend, 8) != 0)
    return "truncated PNG (no IEND chunk at the end of the file)";
  return {};
}

// libjpeg's error manager that records instead of printing: an error jumps
// back (libjpeg's default exits the process), a warning is kept with its text.
struct JpegErrors {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char first_warning[JMSG_LENGTH_MAX];
  char error[JMSG_LENGTH_MAX];
};

void jpeg_on_error(j_common_ptr cinfo) {
  auto *e = reinterpret_cast<JpegErrors *>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, e->error);
  std::longjmp(e->jump, 1);
}

void jpeg_on_message(j_common_ptr cinfo, int level) {
  auto *e = reinterpret_cast<JpegErrors *>(cinfo->err);
  if (level >= 0) return;  // trace messages
  // Corrupt data ("Premature end of JPEG file", "Corrupt JPEG data: ...")
  // is a warning to libjpeg, which decodes on and fills the rest in.
  if (e->mgr.num_warnings++ == 0) (*cinfo->err->format_message)(cinfo, e->first_warning);
}

// Decodes a JPEG with libjpeg, the library jpegdec uses, and judges it by the
// decoder's own result: every scanline decoded, no error and no warning.
// jpegdec itself shows none of this: a file cut in half with FF D9 appended
// decodes, half grey, with no message. Empty if whole, else why not.
std::string check_jpeg_decodes(const guint8 *data, gsize size) {
  jpeg_decompress_struct cinfo;
  JpegErrors errors;
  std::memset(&errors, 0, sizeof errors);
  cinfo.err = jpeg_std_error(&errors.mgr);
  errors.mgr.error_exit = &jpeg_on_error;
  errors.mgr.emit_message = &jpeg_on_message;
  // Decoded rows go here; allocated by libjpeg's pool, freed with cinfo.
  if (setjmp(errors.jump)) {
    jpeg_destroy_decompress(&cinfo);
    return std::string("corrupt JPEG: the decoder failed: ") + errors.error;
  }
  jpeg_create_decompress(&cinfo);
  jpeg_mem_src(&cinfo, data, static_cast<unsigned long>(size));
  jpeg_read_header(&cinfo, TRUE);
  // The scan is what is checked, not the pixels: the smallest output will do.
  cinfo.scale_num = 1;
  cinfo.scale_denom = 8;
  cinfo.dct_method = JDCT_IFAST;
  jpeg_start_decompress(&cinfo);
  const JDIMENSION rows = cinfo.output_height;
  JSAMPARRAY row = (*cinfo.mem->alloc_sarray)(reinterpret_cast<j_common_ptr>(&cinfo), JPOOL_IMAGE,
                                              cinfo.output_width * cinfo.output_components, 1);
  while (cinfo.output_scanline < rows) {
    if (jpeg_read_scanlines(&cinfo, row, 1) != 1) break;
  }
  const JDIMENSION done = cinfo.output_scanline;
  if (done == rows) jpeg_finish_decompress(&cinfo);
  const long warnings = errors.mgr.num_warnings;
  jpeg_destroy_decompress(&cinfo);
  if (done < rows)
    return "corrupt JPEG: the decoder stopped at row " + std::to_string(done) + " of " +
           std::to_string(rows);
  if (warnings > 0)
    return std::string("corrupt JPEG: the decoder reports \"") + errors.first_warning + "\"" +
           (warnings > 1 ? " (and " + std::to_string(warnings - 1) + " more warnings)" : "");
  return {};
}

// Converts the meta of one image into COCO results.
std::vector<Detection> to_detections(GstPoseMeta *meta, int64_t image_id, PersonScore score_kind) {
  std::vector<Detection> out;
  if (meta == nullptr) return out;
  const guint n_kp = gst_pose_meta_get_n_keypoints(meta);
  std::vector<std::string> names(n_kp);
  for (guint i = 0; i < n_kp; ++i) {
    const gchar *n = gst_pose_meta_get_keypoint_name(meta, i);
    names[i] = n ? n : "";
  }
  const auto map =
      pose::eval::coco17_from_names(std::vector<std::string_view>(names.begin(), names.end()));
  for (guint p = 0; p < gst_pose_meta_get_n_people(meta); ++p) {
    guint n = 0;
    const GstPoseKeypoint *kps = gst_pose_meta_get_keypoints(meta, p, &n);
    if (kps == nullptr) continue;
    Detection d;
    d.image_id = image_id;
    d.category_id = 1;
    d.keypoints.assign(3 * kCocoKeypoints, 0.0);
    for (int k = 0; k < kCocoKeypoints; ++k) {
      const int src = map[k];
      if (src < 0 || static_cast<guint>(src) >= n || !kps[src].visible) continue;
      d.keypoints[3 * k] = kps[src].x;
      d.keypoints[3 * k + 1] = kps[src].y;
      d.keypoints[3 * k + 2] = kps[src].confidence;
    }
    // Both scores come from the meta (docs/METADATA.md, "Scores").
    d.score = score_kind == PersonScore::kOpenPose
                  ? gst_pose_meta_get_person_openpose_score(meta, p)
                  : gst_pose_meta_get_person_score(meta, p);
    out.push_back(std::move(d));
  }
  return out;
}

// appsrc ! DEC ! videoconvert ! posepaf ! tee ! (queue ! poseparse ! appsink) x variants
class EvalPipeline {
 public:
  ~EvalPipeline() {
    if (pipeline_) {
      gst_element_set_state(pipeline_, GST_STATE_NULL);
      gst_object_unref(pipeline_);
    }
    if (bus_) gst_object_unref(bus_);
  }

  bool build(const char *decoder, const char *caps, const std::vector<Setting> &settings,
             const std::vector<Variant> &variants, std::string *error) {
    pipeline_ = gst_pipeline_new("eval");
    bus_ = gst_element_get_bus(pipeline_);
    GstElement *dec = nullptr, *conv = nullptr, *tee = nullptr;
    if (!(src_ = add("appsrc", error)) || !(dec = dec_ = add(decoder, error)) ||
        !(conv = add("videoconvert", error)) || !(paf_ = add("posepaf", error)) ||
        !(tee = add("tee", error)))
      return false;
    if (!gst_element_link_many(src_, dec, conv, paf_, tee, nullptr)) {
      *error =
          std::string("could not link appsrc ! ") + decoder + " ! videoconvert ! posepaf ! tee";
      return false;
    }
    GstCaps *c = gst_caps_from_string(caps);
    g_object_set(src_, "caps", c, "format", GST_FORMAT_TIME, "block", FALSE, nullptr);
    gst_caps_unref(c);
    std::vector<GstElement *> parses;
    for (size_t i = 0; i < variants.size(); ++i) {
      // A queue per branch: each appsink blocks in preroll until the whole
      // pipeline is PLAYING, which needs every branch to get the frame.
      GstElement *queue = add("queue", error);
      GstElement *parse = queue ? add("poseparse", error) : nullptr;
      GstElement *sink = parse ? add("appsink", error) : nullptr;
      if (sink == nullptr) return false;
      if (!gst_element_link_many(tee, queue, parse, sink, nullptr)) {
        *error = "could not link tee ! queue ! poseparse ! appsink";
        return false;
      }
      g_object_set(sink, "sync", FALSE, "emit-signals", FALSE, nullptr);
      parses.push_back(parse);
      sinks_.push_back(sink);
    }
    // Shared settings first, then each variant's own (the variant wins).
    if (!apply_settings(paf_, parses, settings, error)) return false;
    for (size_t i = 0; i < variants.size(); ++i)
      if (!apply_variant(parses[i], variants[i], error)) return false;
    return true;
  }

  bool start(std::string *error) {
    // bus_error() is true when it found the reason: the start still failed
    // (this returned true with the error consumed, and the first image then
    // waited for the 300 s timeout).
    if (gst_element_set_state(pipeline_, GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE)
      return failed_with_bus_error(error, "the pipeline failed to start");
    return true;
  }

  // Pushes one encoded image and collects one sample per branch; out[i] gets
  // the detections of branch i.
  // expected_width/height: the annotation's image size (0: not given), which
  // the decoded frame must have.
  bool run(GBytes *encoded, int64_t image_id, int expected_width, int expected_height,
           PersonScore score_kind, std::vector<std::vector<Detection>> *out, std::string *error) {
    GstBuffer *buf = gst_buffer_new_wrapped_bytes(encoded);
    GST_BUFFER_PTS(buf) = frame_ * GST_SECOND;
    GST_BUFFER_DURATION(buf) = GST_SECOND;
    ++frame_;
    if (gst_app_src_push_buffer(GST_APP_SRC(src_), buf) != GST_FLOW_OK)
      return failed_with_bus_error(error, "the pipeline refused the image");
    out->assign(sinks_.size(), {});
    const gint64 deadline = g_get_monotonic_time() + kImageTimeoutUs;
    for (size_t i = 0; i < sinks_.size(); ++i) {
      GstSample *sample = nullptr;
      while (sample == nullptr) {
        sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sinks_[i]), 50 * GST_MSECOND);
        if (sample) break;
        if (bus_error(error)) return false;
        if (gst_app_sink_is_eos(GST_APP_SINK(sinks_[i])))
          return fail(error, "the pipeline ended without producing a frame");
        if (g_get_monotonic_time() > deadline)
          return fail(error,
                      "no frame after " + std::to_string(kImageTimeoutUs / G_USEC_PER_SEC) + " s");
      }
      GstBuffer *b = gst_sample_get_buffer(sample);
      GstPoseMeta *meta = b ? gst_buffer_get_pose_meta(b) : nullptr;
      if (meta == nullptr) {
        gst_sample_unref(sample);
        return fail(error, "the frame carries no GstPoseMeta");
      }
      const int w = static_cast<int>(gst_pose_meta_get_width(meta));
      const int h = static_cast<int>(gst_pose_meta_get_height(meta));
      if ((expected_width > 0 && w != expected_width) ||
          (expected_height > 0 && h != expected_height)) {
        gst_sample_unref(sample);
        return fail(error, "the image decodes to " + std::to_string(w) + "x" + std::to_string(h) +
                               " but the annotations give " + std::to_string(expected_width) + "x" +
                               std::to_string(expected_height) +
                               " (keypoints would be scored in the wrong frame)");
      }
      (*out)[i] = to_detections(meta, image_id, score_kind);
      gst_sample_unref(sample);
    }
    return true;
  }

 private:
  GstElement *add(const char *factory, std::string *error) {
    GstElement *e = make(factory, error);
    if (e) gst_bin_add(GST_BIN(pipeline_), e);
    return e;
  }
  static bool fail(std::string *error, const std::string &msg) {
    *error = msg;
    return false;
  }
  // False, with the pipeline's own error if one is on the bus, else fallback.
  bool failed_with_bus_error(std::string *error, const std::string &fallback) {
    if (!bus_error(error)) *error = fallback;
    return false;
  }
  // True (and *error set) if an ERROR message is waiting on the bus, or a
  // WARNING from the decoder: it warns and drops the frame (or decodes it
  // half grey) where an image is corrupt, so no result should come from it.
  bool bus_error(std::string *error) {
    GstMessage *msg = nullptr;
    while ((msg = gst_bus_pop_filtered(
                bus_, static_cast<GstMessageType>(GST_MESSAGE_ERROR | GST_MESSAGE_WARNING)))) {
      if (GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR ||
          GST_MESSAGE_SRC(msg) == GST_OBJECT_CAST(dec_))
        break;
      gst_message_unref(msg);  // other warnings are not about this image
    }
    if (msg == nullptr) return false;
    GError *err = nullptr;
    gchar *dbg = nullptr;
    if (GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR)
      gst_message_parse_error(msg, &err, &dbg);
    else
      gst_message_parse_warning(msg, &err, &dbg);
    *error = std::string(GST_OBJECT_NAME(GST_MESSAGE_SRC(msg))) + ": " +
             (err ? err->message : "error") + (dbg ? std::string(" (") + dbg + ")" : "");
    g_clear_error(&err);
    g_free(dbg);
    gst_message_unref(msg);
    return true;
  }

  GstElement *pipeline_ = nullptr;
  GstBus *bus_ = nullptr;
  GstElement *src_ = nullptr;
  GstElement *dec_ = nullptr;
  GstElement *paf_ = nullptr;
  std::vector<GstElement *> sinks_;
  guint64 frame_ = 0;
};

std::string join_path(const std::string &dir, const std::string &file) {
  gchar *p = g_build_filename(dir.c_str(), file.c_str(), nullptr);
  std::string s = p;
  g_free(p);
  return s;
}

// OUT.json -> OUT.NAME.json
std::string variant_path(const std::string &results, const std::string &name) {
  std::string stem = results;
  if (g_str_has_suffix(stem.c_str(), ".json")) stem.resize(stem.size() - 5);
  return stem + "." + name + ".json";
}

bool parse_variant(const char *text, Variant *v, std::string *error) {
  const char *colon = std::strchr(text, ':');
  if (colon == nullptr || colon == text) {
    *error = std::string("--variant expects NAME:PROPERTY=VALUE[,PROPERTY=VALUE...], got '") +
             text + "'";
    return false;
  }
  v->name.assign(text, colon - text);
  for (char c : v->name)
    if (!g_ascii_isalnum(c) && c != '-' && c != '_' && c != '.' && c != '=') {
      *error = "--variant name '" + v->name + "' may only use letters, digits, - _ . =";
      return false;
    }
  gchar **parts = g_strsplit(colon + 1, ",", -1);
  for (gchar **p = parts; *p; ++p) {
    const char *eq = std::strchr(*p, '=');
    if (eq == nullptr || eq == *p) {
      *error =
          std::string("--variant '") + v->name + "': expected PROPERTY=VALUE, got '" + *p + "'";
      g_strfreev(parts);
      return false;
    }
    v->settings.push_back({std::string(*p, eq - *p), std::string(eq + 1)});
  }
  g_strfreev(parts);
  return true;
}

bool evaluate_and_print(const pose::eval::Dataset &ds, const std::vector<Detection> &dets,
                        const std::string &variant) {
  auto result = pose::eval::evaluate(ds, dets);
  if (!result.ok()) {
    g_printerr("gst-pose-eval: evaluation failed: %s\n", result.error().c_str());
    return false;
  }
  const auto &r = result.value();
  if (!variant.empty()) {
    using namespace pose::eval;
    std::printf("variant %s: AP=%.6f AP50=%.6f AP75=%.6f AR=%.6f detections=%d\n", variant.c_str(),
                r.stats[kAP], r.stats[kAP50], r.stats[kAP75], r.stats[kAR], r.num_detections);
    return true;
  }
  g_printerr("evaluated %d images, %d scored people, %d detections\n", r.num_images,
             r.num_scored_gt, r.num_detections);
  std::fputs(pose::eval::format_summary(r).c_str(), stdout);
  std::printf("AP=%.6f\n", r.stats[pose::eval::kAP]);
  return true;
}

}  // namespace

int main(int argc, char **argv) {
  Options o;
  const GOptionEntry entries[] = {
      {"annotations", 'a', 0, G_OPTION_ARG_FILENAME, &o.annotations,
       "COCO keypoint annotation file (ground truth)", "A.json"},
      {"images", 'i', 0, G_OPTION_ARG_FILENAME, &o.images,
       "Folder of the images named by the annotations' file_name", "DIR"},
      {"results", 'r', 0, G_OPTION_ARG_FILENAME, &o.results,
       "COCO results file to write (or to read with --evaluate-only)", "OUT.json"},
      {"model", 'm', 0, G_OPTION_ARG_STRING, &o.model,
       "posepaf model by name (default, fast, accurate, mobilenet-v2-1.4, ...; gst-inspect-1.0 "
       "posepaf lists them)",
       "NAME"},
      {"model-file", 0, 0, G_OPTION_ARG_FILENAME, &o.model_file, "posepaf model-file", "F"},
      {"model-config", 0, 0, G_OPTION_ARG_FILENAME, &o.model_config, "posepaf model-config", "C"},
      {"net-width", 0, 0, G_OPTION_ARG_INT, &o.net_width,
       "posepaf net-width (-1: from the aspect ratio)", "W"},
      {"net-height", 0, 0, G_OPTION_ARG_INT, &o.net_height, "posepaf net-height", "H"},
      {"scale-number", 0, 0, G_OPTION_ARG_INT, &o.scale_number, "posepaf scale-number", "N"},
      {"scale-gap", 0, 0, G_OPTION_ARG_DOUBLE, &o.scale_gap, "posepaf scale-gap", "G"},
      {"set", 's', 0, G_OPTION_ARG_STRING_ARRAY, &o.sets,
       "Set a property of posepaf or poseparse (whichever has it); repeatable", "PROPERTY=VALUE"},
      {"variant", 'V', 0, G_OPTION_ARG_STRING_ARRAY, &o.variants,
       "Also evaluate a poseparse with these settings on the same network output; results go "
       "to OUT.NAME.json; repeatable",
       "NAME:PROPERTY=VALUE[,...]"},
      {"evaluate-only", 0, 0, G_OPTION_ARG_NONE, &o.evaluate_only,
       "Do not run the pipeline: evaluate an existing --results file", nullptr},
      {"pipeline-per-image", 0, 0, G_OPTION_ARG_NONE, &o.per_image,
       "Build a new pipeline (and load the model) for every image", nullptr},
      {"limit", 0, 0, G_OPTION_ARG_INT, &o.limit, "Only the first N images (0: all)", "N"},
      {"person-score", 0, 0, G_OPTION_ARG_STRING, &o.person_score,
       "Result score: openpose (sum / (model parts + limbs), default) or mean (sum / found parts)",
       "KIND"},
      {"quiet", 'q', 0, G_OPTION_ARG_NONE, &o.quiet, "No per-image progress on stderr", nullptr},
      {nullptr, 0, 0, G_OPTION_ARG_NONE, nullptr, nullptr, nullptr}};

  GOptionContext *ctx = g_option_context_new("- COCO keypoint evaluation of gst-pose");
  g_option_context_add_main_entries(ctx, entries, nullptr);
  g_option_context_add_group(ctx, gst_init_get_option_group());
  GError *err = nullptr;
  if (!g_option_context_parse(ctx, &argc, &argv, &err)) {
    g_printerr("gst-pose-eval: %s\n", err->message);
    g_clear_error(&err);
    g_option_context_free(ctx);
    return kExitBadInput;
  }
  g_option_context_free(ctx);

  if (!o.annotations || !o.results || (!o.evaluate_only && !o.images)) {
    g_printerr(
        "gst-pose-eval: --annotations and --results are required, and --images unless "
        "--evaluate-only (see --help)\n");
    return kExitBadInput;
  }
  PersonScore score_kind = PersonScore::kOpenPose;
  if (o.person_score && g_strcmp0(o.person_score, "mean") == 0) {
    score_kind = PersonScore::kMean;
  } else if (o.person_score && g_strcmp0(o.person_score, "openpose") != 0) {
    g_printerr("gst-pose-eval: --person-score must be 'openpose' or 'mean', not '%s'\n",
               o.person_score);
    return kExitBadInput;
  }

  auto ds = pose::eval::load_dataset(o.annotations);
  if (!ds.ok()) {
    g_printerr("gst-pose-eval: cannot read the annotations: %s\n", ds.error().c_str());
    return kExitBadInput;
  }
  const pose::eval::Dataset &dataset = ds.value();

  if (o.evaluate_only) {
    auto dets = pose::eval::load_results(o.results);
    if (!dets.ok()) {
      g_printerr("gst-pose-eval: cannot read the results: %s\n", dets.error().c_str());
      return kExitBadInput;
    }
    return evaluate_and_print(dataset, dets.value(), "") ? 0 : kExitBadInput;
  }

  // Settings in order: the dedicated options, then --set (later wins).
  std::vector<Setting> settings;
  if (o.model) settings.push_back({"model", o.model});
  if (o.model_file) settings.push_back({"model-file", o.model_file});
  if (o.model_config) settings.push_back({"model-config", o.model_config});
  if (o.net_width != 0) settings.push_back({"net-width", std::to_string(o.net_width)});
  if (o.net_height != 0) settings.push_back({"net-height", std::to_string(o.net_height)});
  if (o.scale_number != 0) settings.push_back({"scale-number", std::to_string(o.scale_number)});
  if (o.scale_gap != 0) {
    gchar buf[G_ASCII_DTOSTR_BUF_SIZE];
    settings.push_back({"scale-gap", g_ascii_dtostr(buf, sizeof buf, o.scale_gap)});
  }
  for (gchar **s = o.sets; s && *s; ++s) {
    const char *eq = std::strchr(*s, '=');
    if (eq == nullptr || eq == *s) {
      g_printerr("gst-pose-eval: --set expects PROPERTY=VALUE, got '%s'\n", *s);
      return kExitBadInput;
    }
    settings.push_back({std::string(*s, eq - *s), std::string(eq + 1)});
  }
  std::vector<Variant> variants(1);  // [0]: the main results
  for (gchar **v = o.variants; v && *v; ++v) {
    Variant var;
    std::string error;
    if (!parse_variant(*v, &var, &error)) {
      g_printerr("gst-pose-eval: %s\n", error.c_str());
      return kExitBadInput;
    }
    for (const Variant &other : variants)
      if (other.name == var.name) {
        g_printerr("gst-pose-eval: --variant name '%s' given twice\n", var.name.c_str());
        return kExitBadInput;
      }
    variants.push_back(std::move(var));
  }

  // Every image must exist, in one format, before the (slow) run starts.
  std::vector<const pose::eval::ImageInfo *> images;
  const char *decoder = nullptr, *caps = nullptr;
  for (const auto &im : dataset.images) {
    if (o.limit > 0 && static_cast<int>(images.size()) >= o.limit) break;
    if (im.file_name.empty()) {
      g_printerr("gst-pose-eval: image id %" G_GINT64_FORMAT " has no file_name in %s\n",
                 static_cast<gint64>(im.id), o.annotations);
      return kExitBadInput;
    }
    const std::string path = join_path(o.images, im.file_name);
    if (!g_file_test(path.c_str(), G_FILE_TEST_EXISTS)) {
      g_printerr("gst-pose-eval: image '%s' (id %" G_GINT64_FORMAT ") not found in '%s'\n",
                 im.file_name.c_str(), static_cast<gint64>(im.id), o.images);
      return kExitBadInput;
    }
    // There but not a regular file (a FIFO, a folder): named as what it is.
    if (std::string why; !pose::check_regular_file(path, &why)) {
      g_printerr("gst-pose-eval: image (id %" G_GINT64_FORMAT "): %s\n", static_cast<gint64>(im.id),
                 why.c_str());
      return kExitBadInput;
    }
    const char *d = nullptr, *c = nullptr;
    if (!decoder_for(path, &d, &c)) {
      g_printerr("gst-pose-eval: image '%s': only JPEG and PNG images are supported\n",
                 path.c_str());
      return kExitBadInput;
    }
    if (decoder && g_strcmp0(d, decoder) != 0) {
      g_printerr("gst-pose-eval: image '%s' is not a %s like the others; use one format\n",
                 path.c_str(), decoder);
      return kExitBadInput;
    }
    decoder = d;
    caps = c;
    images.push_back(&im);
  }

  // Build the pipeline once up front, so that a bad --set or --variant fails
  // before any work (and at once, even with --pipeline-per-image).
  std::string error;
  auto pipeline = std::make_unique<EvalPipeline>();
  if (!pipeline->build(decoder ? decoder : "jpegdec", caps ? caps : "image/jpeg", settings,
                       variants, &error)) {
    g_printerr("gst-pose-eval: %s\n", error.c_str());
    return kExitBadInput;
  }
  if (!images.empty() && !pipeline->start(&error)) {
    g_printerr("gst-pose-eval: %s\n", error.c_str());
    return kExitRunFailed;
  }

  std::vector<std::vector<Detection>> all(variants.size());
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t i = 0; i < images.size(); ++i) {
    const auto t = std::chrono::steady_clock::now();
    const std::string path = join_path(o.images, images[i]->file_name);
    // Only a regular file, opened without blocking (a FIFO named like an
    // image would wait forever).
    std::string bytes, why;
    if (!pose::read_regular_file(path, &bytes, &why)) {
      g_printerr("gst-pose-eval: cannot read image: %s\n", why.c_str());
      return kExitBadInput;
    }
    const gsize length = bytes.size();
    auto *contents = static_cast<gchar *>(g_memdup2(bytes.data(), length));
    const std::string damage =
        check_image_bytes(decoder, reinterpret_cast<const guint8 *>(contents), length);
    if (!damage.empty()) {
      g_free(contents);
      g_printerr("gst-pose-eval: image '%s' (id %" G_GINT64_FORMAT ") cannot be used: %s\n",
                 path.c_str(), static_cast<gint64>(images[i]->id), damage.c_str());
      return kExitBadInput;
    }
    if (o.per_image && i > 0) {
      pipeline = std::make_unique<EvalPipeline>();
      if (!pipeline->build(decoder, caps, settings, variants, &error) || !pipeline->start(&error)) {
        g_free(contents);
        g_printerr("gst-pose-eval: %s\n", error.c_str());
        return kExitRunFailed;
      }
    }
    std::vector<std::vector<Detection>> found;
    if (!pipeline->run(g_bytes_new_take(contents, length), images[i]->id, images[i]->width,
                       images[i]->height, score_kind, &found, &error)) {
      g_printerr("gst-pose-eval: image '%s' failed: %s\n", path.c_str(), error.c_str());
      return kExitRunFailed;
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
    if (!o.quiet)
      g_printerr("[%zu/%zu] %s: %zu people (%.0f ms)\n", i + 1, images.size(),
                 images[i]->file_name.c_str(), found[0].size(), ms);
    for (size_t v = 0; v < variants.size(); ++v)
      all[v].insert(all[v].end(), found[v].begin(), found[v].end());
  }
  pipeline.reset();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  g_printerr("ran %zu images in %.1f s, %zu people found\n", images.size(), secs, all[0].size());

  // With --limit the GT of the skipped images would count as misses: evaluate
  // the images that ran only.
  pose::eval::Dataset subset = dataset;
  if (o.limit > 0) {
    subset.images.clear();
    for (const auto *im : images) subset.images.push_back(*im);
  }
  // Variants first, so that the last line stays the main AP.
  for (size_t v = variants.size(); v-- > 0;) {
    const std::string path = v == 0 ? o.results : variant_path(o.results, variants[v].name);
    if (auto werr = pose::eval::save_results(path, all[v])) {
      g_printerr("gst-pose-eval: %s\n", werr->c_str());
      return kExitBadInput;
    }
  }
  for (size_t v = 1; v < variants.size(); ++v)
    if (!evaluate_and_print(subset, all[v], variants[v].name)) return kExitBadInput;
  if (!evaluate_and_print(subset, all[0], "")) return kExitBadInput;
  std::fflush(stdout);
  return 0;
}
