// gst-pose-eval: runs every image of a COCO keypoint annotation file through
// the real gst-pose elements (posepaf, poseparse), writes COCO keypoint
// results and prints pycocotools' ten keypoint numbers, then "AP=<value>".
//
//   gst-pose-eval --annotations A.json --images DIR --results OUT.json
//       [--model-file F] [--model-config C] [--net-width W] [--net-height H]
//       [--scale-number N] [--scale-gap G] [--set PROPERTY=VALUE ...]
//   gst-pose-eval --annotations A.json --results R.json --evaluate-only
//
// Each image runs in its own pipeline
//   filesrc location=IMG ! jpegdec ! videoconvert ! posepaf ! poseparse ! appsink
// and its GstPoseMeta becomes COCO results: keypoints mapped to COCO-17 from
// the model's layout by name (tools/coco_mapping.h), x = y = c = 0 for a missing
// keypoint, keypoint score = confidence, and as person score OpenPose's
// (sum of part and limb scores) / (parts + limbs of the model), which is what
// OpenPose writes for COCO (docs/ACCURACY.md). Progress goes to stderr.
//
// Exit status: 0 on success, 1 when a pipeline fails, 2 for bad arguments or
// input files (a missing image, a malformed annotation file).
#include <gst/app/app.h>
#include <gst/gst.h>
#include <gst/pose/pose_meta.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "coco_eval.h"
#include "coco_mapping.h"
#include "gst_pose_config.h"
#include "pose/models.h"

namespace {

using pose::eval::Detection;
using pose::eval::kCocoKeypoints;

constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;
// Upper bound for one image (model load + forward passes); a pipeline that
// produces nothing within it is reported, not waited on forever.
constexpr GstClockTime kImageTimeout = 300 * GST_SECOND;

struct Options {
  gchar *annotations = nullptr;
  gchar *images = nullptr;
  gchar *results = nullptr;
  gchar *model_file = nullptr;
  gchar *model_config = nullptr;
  gint net_width = 0;  // 0: not given (the element's default)
  gint net_height = 0;
  gint scale_number = 0;
  gdouble scale_gap = 0;
  gchar **sets = nullptr;
  gboolean evaluate_only = FALSE;
  gboolean quiet = FALSE;
  gint limit = 0;
  gchar *person_score = nullptr;  // "openpose" (default) or "mean"
  ~Options() {
    g_free(annotations);
    g_free(images);
    g_free(results);
    g_free(model_file);
    g_free(model_config);
    g_strfreev(sets);
    g_free(person_score);
  }
};

struct Setting {
  std::string name;
  std::string value;
};

struct ElementDeleter {
  void operator()(GstElement *e) const { gst_object_unref(e); }
};
using ElementPtr = std::unique_ptr<GstElement, ElementDeleter>;

enum class PersonScore { kOpenPose, kMean };

// Sets `name` from its string form on `element`; false with a message if the
// value does not parse for the property's type.
bool set_from_string(GstElement *element, GParamSpec *pspec, const std::string &value,
                     std::string *error) {
  GValue v = G_VALUE_INIT;
  g_value_init(&v, G_PARAM_SPEC_VALUE_TYPE(pspec));
  if (!gst_value_deserialize(&v, value.c_str())) {
    g_value_unset(&v);
    *error = "invalid value '" + value + "' for property '" + pspec->name + "' of " +
             GST_OBJECT_NAME(element) + " (type " + g_type_name(G_PARAM_SPEC_VALUE_TYPE(pspec)) +
             ")";
    return false;
  }
  g_object_set_property(G_OBJECT(element), pspec->name, &v);
  g_value_unset(&v);
  return true;
}

// The --set rule: the property goes to whichever of posepaf and poseparse has
// it (both, if both do); an error if neither has it.
bool apply_settings(GstElement *paf, GstElement *parse, const std::vector<Setting> &settings,
                    std::string *error) {
  for (const Setting &s : settings) {
    bool found = false;
    for (GstElement *e : {paf, parse}) {
      GParamSpec *pspec = g_object_class_find_property(G_OBJECT_GET_CLASS(e), s.name.c_str());
      if (pspec == nullptr || !(pspec->flags & G_PARAM_WRITABLE)) continue;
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

GstElement *make(const char *factory, const char *name, std::string *error) {
  GstElement *e = gst_element_factory_make(factory, name);
  if (e == nullptr)
    *error = std::string("GStreamer element '") + factory +
             "' not found (is GST_PLUGIN_PATH set to the gst-pose plugin's folder?)";
  return e;
}

const char *decoder_for(const std::string &path) {
  std::string lower = path;
  for (char &c : lower) c = static_cast<char>(g_ascii_tolower(c));
  auto ends = [&](const char *suffix) { return g_str_has_suffix(lower.c_str(), suffix); };
  if (ends(".jpg") || ends(".jpeg")) return "jpegdec";
  if (ends(".png")) return "pngdec";
  return nullptr;
}

struct ImageOutcome {
  bool ok = false;
  std::string error;
  std::vector<Detection> detections;
};

// Converts the meta of one image into COCO results.
std::vector<Detection> to_detections(const GstPoseMeta *meta, int64_t image_id,
                                     PersonScore score_kind) {
  std::vector<Detection> out;
  if (meta == nullptr) return out;
  const guint n_kp = gst_pose_meta_get_n_keypoints(meta);
  std::vector<std::string> names(n_kp);
  std::vector<std::string_view> views;
  for (guint i = 0; i < n_kp; ++i) {
    const gchar *n = gst_pose_meta_get_keypoint_name(meta, i);
    names[i] = n ? n : "";
  }
  for (const std::string &n : names) views.push_back(n);
  const auto map = pose::eval::coco17_from_names(views);
  // OpenPose divides the summed part and limb scores by parts + limbs of the
  // model (37 for COCO-18), a constant per model.
  double denom = n_kp;
  GstPoseModelType model_type;
  if (gst_pose_layout_get_model_type(gst_pose_meta_get_layout(meta), &model_type))
    denom = pose::model_def(static_cast<pose::ModelType>(model_type)).num_parts() +
            static_cast<double>(
                pose::model_def(static_cast<pose::ModelType>(model_type)).limbs.size());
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
    const double sum = gst_pose_meta_get_person_score(meta, p);
    const guint visible = gst_pose_meta_get_n_visible_keypoints(meta, p);
    d.score = score_kind == PersonScore::kOpenPose ? sum / denom
                                                   : (visible ? sum / visible : 0.0);
    out.push_back(std::move(d));
  }
  return out;
}

ImageOutcome run_image(const std::string &path, int64_t image_id,
                       const std::vector<Setting> &settings, PersonScore score_kind) {
  ImageOutcome res;
  const char *decoder = decoder_for(path);
  if (decoder == nullptr) {
    res.error = "'" + path + "': only JPEG and PNG images are supported";
    return res;
  }
  ElementPtr pipeline(gst_pipeline_new("eval"));
  GstElement *src = make("filesrc", "src", &res.error);
  GstElement *dec = src ? make(decoder, "dec", &res.error) : nullptr;
  GstElement *conv = dec ? make("videoconvert", "conv", &res.error) : nullptr;
  GstElement *paf = conv ? make("posepaf", "paf", &res.error) : nullptr;
  GstElement *parse = paf ? make("poseparse", "parse", &res.error) : nullptr;
  GstElement *sink = parse ? make("appsink", "sink", &res.error) : nullptr;
  GstElement *all[] = {src, dec, conv, paf, parse, sink};
  if (sink == nullptr) {
    for (GstElement *e : all)
      if (e) gst_object_unref(gst_object_ref_sink(e));
    return res;
  }
  for (GstElement *e : all) gst_bin_add(GST_BIN(pipeline.get()), e);
  if (!gst_element_link_many(src, dec, conv, paf, parse, sink, nullptr)) {
    res.error = "could not link filesrc ! " + std::string(decoder) +
                " ! videoconvert ! posepaf ! poseparse ! appsink";
    return res;
  }
  g_object_set(src, "location", path.c_str(), nullptr);
  g_object_set(sink, "sync", FALSE, "max-buffers", 1, "drop", FALSE, nullptr);
  if (!apply_settings(paf, parse, settings, &res.error)) return res;

  GstBus *bus = gst_element_get_bus(pipeline.get());
  gst_element_set_state(pipeline.get(), GST_STATE_PLAYING);
  GstSample *sample = nullptr;
  const gint64 deadline = g_get_monotonic_time() + kImageTimeout / GST_USECOND;
  while (sample == nullptr && res.error.empty()) {
    sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 50 * GST_MSECOND);
    if (sample) break;
    GstMessage *msg = gst_bus_pop_filtered(
        bus, static_cast<GstMessageType>(GST_MESSAGE_ERROR | GST_MESSAGE_EOS));
    if (msg && GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR) {
      GError *err = nullptr;
      gchar *dbg = nullptr;
      gst_message_parse_error(msg, &err, &dbg);
      res.error = std::string(GST_OBJECT_NAME(GST_MESSAGE_SRC(msg))) + ": " +
                  (err ? err->message : "error") + (dbg ? std::string(" (") + dbg + ")" : "");
      g_clear_error(&err);
      g_free(dbg);
    } else if (msg) {  // EOS without a frame
      res.error = "the pipeline ended without producing a frame";
    } else if (g_get_monotonic_time() > deadline) {
      res.error = "no frame after " + std::to_string(kImageTimeout / GST_SECOND) + " s";
    }
    if (msg) gst_message_unref(msg);
  }
  if (sample) {
    GstBuffer *buf = gst_sample_get_buffer(sample);
    GstPoseMeta *meta = buf ? gst_buffer_get_pose_meta(buf) : nullptr;
    if (meta == nullptr) {
      res.error = "the frame carries no GstPoseMeta (is poseparse in the pipeline?)";
    } else {
      res.detections = to_detections(meta, image_id, score_kind);
      res.ok = true;
    }
    gst_sample_unref(sample);
  }
  gst_element_set_state(pipeline.get(), GST_STATE_NULL);
  gst_object_unref(bus);
  return res;
}

// Checks every --set name against fresh elements before any image runs, so a
// typo fails at once and not after the first image.
bool check_settings(const std::vector<Setting> &settings, std::string *error) {
  GstElement *paf = make("posepaf", nullptr, error);
  if (!paf) return false;
  GstElement *parse = make("poseparse", nullptr, error);
  if (!parse) {
    gst_object_unref(gst_object_ref_sink(paf));
    return false;
  }
  gst_object_ref_sink(paf);
  gst_object_ref_sink(parse);
  bool ok = apply_settings(paf, parse, settings, error);
  gst_object_unref(paf);
  gst_object_unref(parse);
  return ok;
}

std::string join_path(const std::string &dir, const std::string &file) {
  gchar *p = g_build_filename(dir.c_str(), file.c_str(), nullptr);
  std::string s = p;
  g_free(p);
  return s;
}

int print_evaluation(const pose::eval::Dataset &ds, const std::vector<Detection> &dets) {
  auto result = pose::eval::evaluate(ds, dets);
  if (!result.ok()) {
    g_printerr("gst-pose-eval: evaluation failed: %s\n", result.error().c_str());
    return kExitBadInput;
  }
  const auto &r = result.value();
  g_printerr("evaluated %d images, %d scored people, %d detections\n", r.num_images,
             r.num_scored_gt, r.num_detections);
  std::fputs(pose::eval::format_summary(r).c_str(), stdout);
  std::printf("AP=%.6f\n", r.stats[pose::eval::kAP]);
  std::fflush(stdout);
  return 0;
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
      {"model-file", 0, 0, G_OPTION_ARG_FILENAME, &o.model_file, "posepaf model-file", "F"},
      {"model-config", 0, 0, G_OPTION_ARG_FILENAME, &o.model_config, "posepaf model-config", "C"},
      {"net-width", 0, 0, G_OPTION_ARG_INT, &o.net_width,
       "posepaf net-width (-1: from the aspect ratio)", "W"},
      {"net-height", 0, 0, G_OPTION_ARG_INT, &o.net_height, "posepaf net-height", "H"},
      {"scale-number", 0, 0, G_OPTION_ARG_INT, &o.scale_number, "posepaf scale-number", "N"},
      {"scale-gap", 0, 0, G_OPTION_ARG_DOUBLE, &o.scale_gap, "posepaf scale-gap", "G"},
      {"set", 's', 0, G_OPTION_ARG_STRING_ARRAY, &o.sets,
       "Set a property of posepaf or poseparse (whichever has it); repeatable",
       "PROPERTY=VALUE"},
      {"evaluate-only", 0, 0, G_OPTION_ARG_NONE, &o.evaluate_only,
       "Do not run the pipeline: evaluate an existing --results file", nullptr},
      {"limit", 0, 0, G_OPTION_ARG_INT, &o.limit, "Only the first N images (0: all)", "N"},
      {"person-score", 0, 0, G_OPTION_ARG_STRING, &o.person_score,
       "Result score: openpose (sum / (parts + limbs), default) or mean (sum / found parts)",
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
    return print_evaluation(dataset, dets.value());
  }

  // Settings in order: the dedicated options, then --set (later wins).
  std::vector<Setting> settings;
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
  std::string error;
  if (!check_settings(settings, &error)) {
    g_printerr("gst-pose-eval: %s\n", error.c_str());
    return kExitBadInput;
  }

  // Every image must exist before the (slow) run starts.
  std::vector<const pose::eval::ImageInfo *> images;
  for (const auto &im : dataset.images) {
    if (o.limit > 0 && static_cast<int>(images.size()) >= o.limit) break;
    if (im.file_name.empty()) {
      g_printerr("gst-pose-eval: image id %" G_GINT64_FORMAT " has no file_name in %s\n",
                 static_cast<gint64>(im.id), o.annotations);
      return kExitBadInput;
    }
    const std::string path = join_path(o.images, im.file_name);
    if (!g_file_test(path.c_str(), G_FILE_TEST_IS_REGULAR)) {
      g_printerr("gst-pose-eval: image '%s' (id %" G_GINT64_FORMAT ") not found in '%s'\n",
                 im.file_name.c_str(), static_cast<gint64>(im.id), o.images);
      return kExitBadInput;
    }
    images.push_back(&im);
  }

  std::vector<Detection> all;
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t i = 0; i < images.size(); ++i) {
    const auto t = std::chrono::steady_clock::now();
    const std::string path = join_path(o.images, images[i]->file_name);
    ImageOutcome out = run_image(path, images[i]->id, settings, score_kind);
    if (!out.ok) {
      g_printerr("gst-pose-eval: image '%s' failed: %s\n", path.c_str(), out.error.c_str());
      return kExitRunFailed;
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
    if (!o.quiet)
      g_printerr("[%zu/%zu] %s: %zu people (%.0f ms)\n", i + 1, images.size(),
                 images[i]->file_name.c_str(), out.detections.size(), ms);
    all.insert(all.end(), out.detections.begin(), out.detections.end());
  }
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  g_printerr("ran %zu images in %.1f s, %zu people found\n", images.size(), secs, all.size());

  if (auto werr = pose::eval::save_results(o.results, all)) {
    g_printerr("gst-pose-eval: %s\n", werr->c_str());
    return kExitBadInput;
  }
  // With --limit the GT of the skipped images would count as misses: evaluate
  // the images that ran only.
  pose::eval::Dataset subset = dataset;
  if (o.limit > 0) {
    subset.images.clear();
    for (const auto *im : images) subset.images.push_back(*im);
  }
  return print_evaluation(subset, all);
}
