// COCO keypoint evaluation (pycocotools' COCOeval, iouType='keypoints').
// The definition is followed step by step, including its tie-breaking, so the
// numbers agree with pycocotools on the same files; see coco_eval.h.
#include "coco_eval.h"

#include <json-glib/json-glib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>

#include "pose/io/json_scan.h"
#include "pose/io/regular_file.h"

namespace pose::eval {

const std::array<const char *, kCocoKeypoints> kCocoKeypointNames = {
    "nose",           "left_eye",   "right_eye",   "left_ear",   "right_ear",   "left_shoulder",
    "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hip",
    "right_hip",      "left_knee",  "right_knee",  "left_ankle", "right_ankle"};

const std::array<double, kCocoKeypoints> kCocoSigmas = {
    .26 / 10.0,  .25 / 10.0, .25 / 10.0, .35 / 10.0, .35 / 10.0, .79 / 10.0,
    .79 / 10.0,  .72 / 10.0, .72 / 10.0, .62 / 10.0, .62 / 10.0, 1.07 / 10.0,
    1.07 / 10.0, .87 / 10.0, .87 / 10.0, .89 / 10.0, .89 / 10.0};

namespace {

// numpy's np.spacing(1): the epsilon pycocotools adds to areas and denominators.
constexpr double kEps = std::numeric_limits<double>::epsilon();

struct GObjectDeleter {
  void operator()(gpointer p) const { g_object_unref(p); }
};
using ParserPtr = std::unique_ptr<JsonParser, GObjectDeleter>;

// ---- JSON field readers (each error names the field and the record) --------

bool is_number(JsonNode *node) {
  if (node == nullptr || !JSON_NODE_HOLDS_VALUE(node)) return false;
  GType t = json_node_get_value_type(node);
  return t == G_TYPE_INT64 || t == G_TYPE_DOUBLE;
}

double number_of(JsonNode *node) {
  if (json_node_get_value_type(node) == G_TYPE_INT64)
    return static_cast<double>(json_node_get_int(node));
  return json_node_get_double(node);
}

std::string where(const char *what, guint index) {
  return std::string(what) + "[" + std::to_string(index) + "]";
}

bool read_number(JsonObject *obj, const char *field, const std::string &ctx, double *out,
                 std::string *error) {
  JsonNode *node = json_object_get_member(obj, field);
  if (!is_number(node)) {
    *error = ctx + ": \"" + field + "\" is missing or not a number";
    return false;
  }
  *out = number_of(node);
  if (!std::isfinite(*out)) {
    *error = ctx + ": \"" + field + "\" is not finite";
    return false;
  }
  return true;
}

bool read_id(JsonObject *obj, const char *field, const std::string &ctx, int64_t *out,
             std::string *error) {
  JsonNode *node = json_object_get_member(obj, field);
  if (node == nullptr || !JSON_NODE_HOLDS_VALUE(node) ||
      json_node_get_value_type(node) != G_TYPE_INT64) {
    *error = ctx + ": \"" + field + "\" is missing or not an integer";
    return false;
  }
  *out = json_node_get_int(node);
  return true;
}

bool read_number_array(JsonObject *obj, const char *field, const std::string &ctx,
                       std::vector<double> *out, std::string *error) {
  JsonNode *node = json_object_get_member(obj, field);
  if (node == nullptr || !JSON_NODE_HOLDS_ARRAY(node)) {
    *error = ctx + ": \"" + field + "\" is missing or not an array";
    return false;
  }
  JsonArray *arr = json_node_get_array(node);
  guint n = json_array_get_length(arr);
  out->resize(n);
  for (guint i = 0; i < n; ++i) {
    JsonNode *e = json_array_get_element(arr, i);
    if (!is_number(e) || !std::isfinite(number_of(e))) {
      *error = ctx + ": \"" + field + "\"[" + std::to_string(i) + "] is not a finite number";
      return false;
    }
    (*out)[i] = number_of(e);
  }
  return true;
}

// JPEG's limit; any image side in an annotation file beyond it is an error.
constexpr int64_t kMaxImageSide = 65535;

Expected<ParserPtr> parse_json(std::string_view text) {
  // Depth, trailing content and NUL bytes first: json-glib recurses per
  // nesting level (a deep file overflows the stack) and keeps the first of
  // two values without a word.
  const pose::JsonScanResult scan = pose::scan_json_structure(text);
  if (!scan.ok) return Expected<ParserPtr>::failure("malformed JSON: " + scan.error);
  ParserPtr parser(json_parser_new());
  GError *err = nullptr;
  if (!json_parser_load_from_data(parser.get(), text.data(), static_cast<gssize>(text.size()),
                                  &err)) {
    std::string msg = std::string("malformed JSON: ") + (err ? err->message : "unknown error");
    g_clear_error(&err);
    return Expected<ParserPtr>::failure(msg);
  }
  if (json_parser_get_root(parser.get()) == nullptr)
    return Expected<ParserPtr>::failure("malformed JSON: empty document");
  return Expected<ParserPtr>::success(std::move(parser));
}

Expected<std::string> read_file(const std::string &path) {
  // Only a regular file, opened without blocking: a FIFO given as the
  // annotations would wait for a writer forever.
  std::string text, error;
  if (!pose::read_regular_file(path, &text, &error)) return Expected<std::string>::failure(error);
  return Expected<std::string>::success(std::move(text));
}

template <typename T>
Expected<T> prefix_error(const std::string &path, Expected<T> e) {
  if (e.ok()) return e;
  return Expected<T>::failure(path + ": " + e.error());
}

// ---- Number formatting -------------------------------------------------------

void append_number(std::string *out, double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, res.ptr);
}

// ---- Evaluation internals ----------------------------------------------------

// Stable descending order of scores (numpy argsort(-scores, kind='mergesort')).
std::vector<int> order_by_score(const std::vector<double> &scores) {
  std::vector<int> idx(scores.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return -scores[a] < -scores[b]; });
  return idx;
}

struct DetRecord {
  const Detection *det = nullptr;
  int64_t id = 0;   // index in the results + 1, as COCO.loadRes numbers them
  double area = 0;  // box of all keypoints, placeholders included
};

// evaluateImg's output for one (image, category, area range).
struct ImageEval {
  bool present = false;  // false where pycocotools returns None
  std::vector<double> det_scores;
  std::vector<int64_t> det_matches;  // [T][D], matched GT id or 0
  std::vector<char> det_ignore;      // [T][D]
  std::vector<char> gt_ignore;       // [G]
  int num_dets = 0;
};

}  // namespace

// ---- Dataset -----------------------------------------------------------------

const ImageInfo *Dataset::find_image(int64_t id) const {
  for (const ImageInfo &im : images)
    if (im.id == id) return &im;
  return nullptr;
}

Expected<Dataset> parse_dataset_json(std::string_view text) {
  using R = Expected<Dataset>;
  auto parsed = parse_json(text);
  if (!parsed.ok()) return R::failure(parsed.error());
  JsonNode *root = json_parser_get_root(parsed.value().get());
  if (!JSON_NODE_HOLDS_OBJECT(root))
    return R::failure("annotations: the top level is not an object");
  JsonObject *top = json_node_get_object(root);
  Dataset ds;
  std::string error;

  const char *lists[] = {"images", "annotations", "categories"};
  for (const char *name : lists) {
    JsonNode *n = json_object_get_member(top, name);
    if (n == nullptr || !JSON_NODE_HOLDS_ARRAY(n))
      return R::failure(std::string("annotations: \"") + name + "\" is missing or not a list");
  }

  JsonArray *images = json_object_get_array_member(top, "images");
  std::set<int64_t> image_ids;
  for (guint i = 0; i < json_array_get_length(images); ++i) {
    JsonNode *n = json_array_get_element(images, i);
    std::string ctx = where("images", i);
    if (!JSON_NODE_HOLDS_OBJECT(n)) return R::failure(ctx + ": not an object");
    JsonObject *o = json_node_get_object(n);
    ImageInfo im;
    if (!read_id(o, "id", ctx, &im.id, &error)) return R::failure(error);
    if (json_object_has_member(o, "file_name")) {
      const char *s = json_object_get_string_member(o, "file_name");
      if (s == nullptr) return R::failure(ctx + ": \"file_name\" is not a string");
      im.file_name = s;
    }
    // Optional, but when given an image size must be one (it is compared
    // with the decoded image).
    for (const char *side : {"width", "height"}) {
      if (!json_object_has_member(o, side)) continue;
      int64_t v = 0;
      if (!read_id(o, side, ctx, &v, &error)) return R::failure(error);
      if (v < 1 || v > kMaxImageSide)
        return R::failure(ctx + ": \"" + side + "\" is " + std::to_string(v) +
                          ", not an image size (1.." + std::to_string(kMaxImageSide) + ")");
      (side[0] == 'w' ? im.width : im.height) = static_cast<int>(v);
    }
    if (!image_ids.insert(im.id).second)
      return R::failure(ctx + ": image id " + std::to_string(im.id) +
                        " is used twice (ids must be unique)");
    ds.images.push_back(std::move(im));
  }

  JsonArray *cats = json_object_get_array_member(top, "categories");
  for (guint i = 0; i < json_array_get_length(cats); ++i) {
    JsonNode *n = json_array_get_element(cats, i);
    std::string ctx = where("categories", i);
    if (!JSON_NODE_HOLDS_OBJECT(n)) return R::failure(ctx + ": not an object");
    JsonObject *o = json_node_get_object(n);
    Category c;
    if (!read_id(o, "id", ctx, &c.id, &error)) return R::failure(error);
    if (json_object_has_member(o, "name")) {
      const char *s = json_object_get_string_member(o, "name");
      if (s) c.name = s;
    }
    ds.categories.push_back(std::move(c));
  }

  JsonArray *anns = json_object_get_array_member(top, "annotations");
  for (guint i = 0; i < json_array_get_length(anns); ++i) {
    JsonNode *n = json_array_get_element(anns, i);
    std::string ctx = where("annotations", i);
    if (!JSON_NODE_HOLDS_OBJECT(n)) return R::failure(ctx + ": not an object");
    JsonObject *o = json_node_get_object(n);
    GtAnnotation a;
    if (!read_id(o, "id", ctx, &a.id, &error) ||
        !read_id(o, "image_id", ctx, &a.image_id, &error) ||
        !read_id(o, "category_id", ctx, &a.category_id, &error) ||
        !read_number(o, "area", ctx, &a.area, &error))
      return R::failure(error);
    // iscrowd is 0/1 in COCO files; accept true/false as well.
    JsonNode *crowd = json_object_get_member(o, "iscrowd");
    if (crowd != nullptr && JSON_NODE_HOLDS_VALUE(crowd) &&
        json_node_get_value_type(crowd) == G_TYPE_BOOLEAN) {
      a.iscrowd = json_node_get_boolean(crowd);
    } else {
      double v = 0;
      if (!read_number(o, "iscrowd", ctx, &v, &error)) return R::failure(error);
      a.iscrowd = v != 0;
    }
    double nk = 0;
    if (!read_number(o, "num_keypoints", ctx, &nk, &error)) return R::failure(error);
    if (nk < 0 || nk > 1e6)
      return R::failure(ctx + ": \"num_keypoints\" is out of range (0..1000000)");
    a.num_keypoints = static_cast<int>(nk);
    std::vector<double> bbox;
    if (!read_number_array(o, "bbox", ctx, &bbox, &error)) return R::failure(error);
    if (bbox.size() != 4) return R::failure(ctx + ": \"bbox\" must have 4 numbers");
    std::copy(bbox.begin(), bbox.end(), a.bbox.begin());
    if (!read_number_array(o, "keypoints", ctx, &a.keypoints, &error)) return R::failure(error);
    if (a.keypoints.size() % 3 != 0)
      return R::failure(ctx + ": \"keypoints\" length is not a multiple of 3");
    ds.annotations.push_back(std::move(a));
  }
  // Ground truth of an image that is not listed would be evaluated against
  // nothing (and silently skipped by the evaluation).
  for (size_t i = 0; i < ds.annotations.size(); ++i)
    if (!image_ids.count(ds.annotations[i].image_id))
      return R::failure(where("annotations", static_cast<guint>(i)) + ": \"image_id\" " +
                        std::to_string(ds.annotations[i].image_id) + " is not in \"images\"");
  return R::success(std::move(ds));
}

Expected<Dataset> load_dataset(const std::string &path) {
  auto text = read_file(path);
  if (!text.ok()) return Expected<Dataset>::failure(text.error());
  return prefix_error(path, parse_dataset_json(text.value()));
}

Expected<std::vector<Detection>> parse_results_json(std::string_view text) {
  using R = Expected<std::vector<Detection>>;
  auto parsed = parse_json(text);
  if (!parsed.ok()) return R::failure(parsed.error());
  JsonNode *root = json_parser_get_root(parsed.value().get());
  if (!JSON_NODE_HOLDS_ARRAY(root)) return R::failure("results: the top level is not a list");
  JsonArray *arr = json_node_get_array(root);
  std::vector<Detection> dets;
  std::string error;
  for (guint i = 0; i < json_array_get_length(arr); ++i) {
    JsonNode *n = json_array_get_element(arr, i);
    std::string ctx = where("results", i);
    if (!JSON_NODE_HOLDS_OBJECT(n)) return R::failure(ctx + ": not an object");
    JsonObject *o = json_node_get_object(n);
    Detection d;
    if (!read_id(o, "image_id", ctx, &d.image_id, &error) ||
        !read_id(o, "category_id", ctx, &d.category_id, &error) ||
        !read_number(o, "score", ctx, &d.score, &error) ||
        !read_number_array(o, "keypoints", ctx, &d.keypoints, &error))
      return R::failure(error);
    if (d.keypoints.empty() || d.keypoints.size() % 3 != 0)
      return R::failure(ctx + ": \"keypoints\" must hold x, y, score triples");
    dets.push_back(std::move(d));
  }
  return R::success(std::move(dets));
}

Expected<std::vector<Detection>> load_results(const std::string &path) {
  auto text = read_file(path);
  if (!text.ok()) return Expected<std::vector<Detection>>::failure(text.error());
  return prefix_error(path, parse_results_json(text.value()));
}

std::string results_to_json(const std::vector<Detection> &detections) {
  std::string out = "[";
  for (size_t i = 0; i < detections.size(); ++i) {
    const Detection &d = detections[i];
    out += i ? ",\n " : "\n ";
    out += "{\"image_id\": " + std::to_string(d.image_id) +
           ", \"category_id\": " + std::to_string(d.category_id) + ", \"keypoints\": [";
    for (size_t k = 0; k < d.keypoints.size(); ++k) {
      if (k) out += ", ";
      append_number(&out, d.keypoints[k]);
    }
    out += "], \"score\": ";
    append_number(&out, d.score);
    out += "}";
  }
  out += detections.empty() ? "]\n" : "\n]\n";
  return out;
}

std::optional<std::string> save_results(const std::string &path,
                                        const std::vector<Detection> &detections) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return "cannot write '" + path + "'";
  out << results_to_json(detections);
  out.close();
  if (!out) return "error while writing '" + path + "'";
  return std::nullopt;
}

// ---- Parameters ----------------------------------------------------------------

std::vector<double> linspace(double start, double stop, int num) {
  std::vector<double> y(static_cast<size_t>(std::max(num, 0)));
  if (num <= 0) return y;
  if (num == 1) {
    y[0] = start;
    return y;
  }
  const double step = (stop - start) / (num - 1);
  for (int i = 0; i < num; ++i) y[i] = static_cast<double>(i) * step + start;
  y[num - 1] = stop;
  return y;
}

EvalParams EvalParams::coco_keypoints() {
  EvalParams p;
  p.sigmas.assign(kCocoSigmas.begin(), kCocoSigmas.end());
  p.iou_thresholds = linspace(.5, 0.95, static_cast<int>(std::round((0.95 - .5) / .05)) + 1);
  p.recall_thresholds = linspace(.0, 1.00, static_cast<int>(std::round((1.00 - .0) / .01)) + 1);
  p.max_dets = 20;
  p.area_ranges = {
      {"all", 0, 1e5 * 1e5}, {"medium", 32.0 * 32, 96.0 * 96}, {"large", 96.0 * 96, 1e5 * 1e5}};
  return p;
}

double EvalResult::precision_at(int t, int r, int k, int a) const {
  const int R = static_cast<int>(params.recall_thresholds.size());
  const int K = static_cast<int>(category_ids.size());
  const int A = static_cast<int>(params.area_ranges.size());
  return precision[((static_cast<size_t>(t) * R + r) * K + k) * A + a];
}

double EvalResult::recall_at(int t, int k, int a) const {
  const int K = static_cast<int>(category_ids.size());
  const int A = static_cast<int>(params.area_ranges.size());
  return recall[(static_cast<size_t>(t) * K + k) * A + a];
}

// ---- OKS ---------------------------------------------------------------------

double compute_oks(const std::vector<double> &d, const GtAnnotation &gt,
                   const std::vector<double> &sigmas) {
  const size_t k = sigmas.size();
  const std::vector<double> &g = gt.keypoints;
  int visible = 0;
  for (size_t i = 0; i < k; ++i)
    if (g[3 * i + 2] > 0) ++visible;
  // Zero-keypoint GT: distance to the GT box doubled on every side.
  const double x0 = gt.bbox[0] - gt.bbox[2], x1 = gt.bbox[0] + gt.bbox[2] * 2;
  const double y0 = gt.bbox[1] - gt.bbox[3], y1 = gt.bbox[1] + gt.bbox[3] * 2;
  double sum = 0;
  int count = 0;
  for (size_t i = 0; i < k; ++i) {
    const double xd = d[3 * i], yd = d[3 * i + 1];
    double dx, dy;
    if (visible > 0) {
      if (!(g[3 * i + 2] > 0)) continue;
      dx = xd - g[3 * i];
      dy = yd - g[3 * i + 1];
    } else {
      dx = std::max(0.0, x0 - xd) + std::max(0.0, xd - x1);
      dy = std::max(0.0, y0 - yd) + std::max(0.0, yd - y1);
    }
    const double var = (sigmas[i] * 2) * (sigmas[i] * 2);
    // Same operation order as pycocotools: d2 / vars / (area + eps) / 2.
    const double e = (dx * dx + dy * dy) / var / (gt.area + kEps) / 2;
    sum += std::exp(-e);
    ++count;
  }
  return count > 0 ? sum / count : 0.0;
}

// ---- evaluate() --------------------------------------------------------------

Expected<EvalResult> evaluate(const Dataset &dataset, const std::vector<Detection> &detections,
                              const EvalParams &params) {
  using R = Expected<EvalResult>;
  const size_t nk = params.sigmas.size();
  if (nk == 0 || params.iou_thresholds.empty() || params.recall_thresholds.empty() ||
      params.area_ranges.empty() || params.max_dets <= 0)
    return R::failure("evaluation parameters are empty");

  // Image and category ids: sorted and unique (np.unique).
  std::vector<int64_t> img_ids;
  for (const ImageInfo &im : dataset.images) img_ids.push_back(im.id);
  std::sort(img_ids.begin(), img_ids.end());
  img_ids.erase(std::unique(img_ids.begin(), img_ids.end()), img_ids.end());
  std::vector<int64_t> cat_ids;
  for (const Category &c : dataset.categories) cat_ids.push_back(c.id);
  std::sort(cat_ids.begin(), cat_ids.end());
  cat_ids.erase(std::unique(cat_ids.begin(), cat_ids.end()), cat_ids.end());

  auto img_index = [&](int64_t id) -> int {
    auto it = std::lower_bound(img_ids.begin(), img_ids.end(), id);
    return it != img_ids.end() && *it == id ? static_cast<int>(it - img_ids.begin()) : -1;
  };
  auto cat_index = [&](int64_t id) -> int {
    auto it = std::lower_bound(cat_ids.begin(), cat_ids.end(), id);
    return it != cat_ids.end() && *it == id ? static_cast<int>(it - cat_ids.begin()) : -1;
  };

  const int I = static_cast<int>(img_ids.size());
  const int K = static_cast<int>(cat_ids.size());
  const int T = static_cast<int>(params.iou_thresholds.size());
  const int Rn = static_cast<int>(params.recall_thresholds.size());
  const int A = static_cast<int>(params.area_ranges.size());

  // Group GT and detections per (image, category), in file order.
  std::vector<std::vector<const GtAnnotation *>> gts(static_cast<size_t>(I) * K);
  for (size_t i = 0; i < dataset.annotations.size(); ++i) {
    const GtAnnotation &a = dataset.annotations[i];
    int ii = img_index(a.image_id), kk = cat_index(a.category_id);
    if (ii < 0 || kk < 0) continue;  // not in images/categories: pycocotools never loads it
    if (a.keypoints.size() != 3 * nk)
      return R::failure("annotation id " + std::to_string(a.id) + " has " +
                        std::to_string(a.keypoints.size() / 3) + " keypoints, expected " +
                        std::to_string(nk));
    gts[static_cast<size_t>(ii) * K + kk].push_back(&a);
  }
  std::vector<std::vector<DetRecord>> dts(static_cast<size_t>(I) * K);
  for (size_t i = 0; i < detections.size(); ++i) {
    const Detection &d = detections[i];
    int ii = img_index(d.image_id);
    if (ii < 0)  // COCO.loadRes asserts the same
      return R::failure("result " + std::to_string(i) + " is for image_id " +
                        std::to_string(d.image_id) + ", which is not in the annotations");
    if (d.keypoints.size() != 3 * nk)
      return R::failure("result " + std::to_string(i) + " has " +
                        std::to_string(d.keypoints.size() / 3) + " keypoints, expected " +
                        std::to_string(nk));
    if (!std::isfinite(d.score))
      return R::failure("result " + std::to_string(i) + " has a non-finite score");
    int kk = cat_index(d.category_id);
    if (kk < 0) continue;  // a category the GT does not have is never evaluated
    double xmin = d.keypoints[0], xmax = xmin, ymin = d.keypoints[1], ymax = ymin;
    for (size_t j = 0; j < nk; ++j) {
      xmin = std::min(xmin, d.keypoints[3 * j]);
      xmax = std::max(xmax, d.keypoints[3 * j]);
      ymin = std::min(ymin, d.keypoints[3 * j + 1]);
      ymax = std::max(ymax, d.keypoints[3 * j + 1]);
    }
    dts[static_cast<size_t>(ii) * K + kk].push_back(
        DetRecord{&d, static_cast<int64_t>(i) + 1, (xmax - xmin) * (ymax - ymin)});
  }

  EvalResult result;
  result.params = params;
  result.category_ids = cat_ids;
  result.num_images = I;
  result.precision.assign(static_cast<size_t>(T) * Rn * K * A, -1.0);
  result.recall.assign(static_cast<size_t>(T) * K * A, -1.0);

  // Per (image, category): detections sorted by score (stable) and cut to
  // max_dets, and the OKS matrix [D][G] in GT file order (computeOks).
  std::vector<std::vector<DetRecord>> sorted_dts(dts.size());
  std::vector<std::vector<double>> ious(dts.size());
  for (size_t c = 0; c < dts.size(); ++c) {
    std::vector<double> scores;
    for (const DetRecord &r : dts[c]) scores.push_back(r.det->score);
    for (int idx : order_by_score(scores)) sorted_dts[c].push_back(dts[c][idx]);
    if (static_cast<int>(sorted_dts[c].size()) > params.max_dets)
      sorted_dts[c].resize(params.max_dets);
    const size_t D = sorted_dts[c].size(), G = gts[c].size();
    if (D == 0 || G == 0) continue;
    ious[c].resize(D * G);
    for (size_t dI = 0; dI < D; ++dI)
      for (size_t g = 0; g < G; ++g)
        ious[c][dI * G + g] =
            compute_oks(sorted_dts[c][dI].det->keypoints, *gts[c][g], params.sigmas);
  }

  for (int k = 0; k < K; ++k) {
    for (int a = 0; a < A; ++a) {
      const AreaRange &rng = params.area_ranges[a];
      std::vector<ImageEval> evals(I);
      for (int i = 0; i < I; ++i) {
        const size_t c = static_cast<size_t>(i) * K + k;
        const auto &gt = gts[c];
        const auto &dt = sorted_dts[c];
        ImageEval &ev = evals[i];
        if (gt.empty() && dt.empty()) continue;  // None
        ev.present = true;
        const size_t G = gt.size(), D = dt.size();
        std::vector<char> ignore(G);
        for (size_t g = 0; g < G; ++g)
          ignore[g] = gt[g]->iscrowd || gt[g]->num_keypoints == 0 || gt[g]->area < rng.lo ||
                      gt[g]->area > rng.hi;
        // GT sorted with ignored ones last (stable).
        std::vector<int> gtind(G);
        std::iota(gtind.begin(), gtind.end(), 0);
        std::stable_sort(gtind.begin(), gtind.end(),
                         [&](int x, int y) { return ignore[x] < ignore[y]; });
        ev.gt_ignore.resize(G);
        for (size_t g = 0; g < G; ++g) ev.gt_ignore[g] = ignore[gtind[g]];
        ev.num_dets = static_cast<int>(D);
        for (const DetRecord &r : dt) ev.det_scores.push_back(r.det->score);
        ev.det_matches.assign(T * D, 0);
        ev.det_ignore.assign(T * D, 0);
        std::vector<int64_t> gt_matches(T * G, 0);
        if (!ious[c].empty()) {
          for (int t = 0; t < T; ++t) {
            for (size_t d = 0; d < D; ++d) {
              double best = std::min(params.iou_thresholds[t], 1 - 1e-10);
              int m = -1;
              for (size_t g = 0; g < G; ++g) {
                const GtAnnotation *gg = gt[gtind[g]];
                // A GT already matched is taken, unless it is a crowd region.
                if (gt_matches[t * G + g] > 0 && !gg->iscrowd) continue;
                // Matched to a real GT and only ignored ones remain: stop.
                if (m > -1 && ev.gt_ignore[m] == 0 && ev.gt_ignore[g] == 1) break;
                const double oks = ious[c][d * G + gtind[g]];
                if (oks < best) continue;
                best = oks;
                m = static_cast<int>(g);
              }
              if (m == -1) continue;
              ev.det_ignore[t * D + d] = ev.gt_ignore[m];
              // pycocotools stores ids and tests them for truth; kept as is.
              ev.det_matches[t * D + d] = gt[gtind[m]]->id;
              gt_matches[t * G + m] = dt[d].id;
            }
          }
        }
        // Unmatched detections outside the area range are ignored.
        for (int t = 0; t < T; ++t)
          for (size_t d = 0; d < D; ++d)
            if (ev.det_matches[t * D + d] == 0 && (dt[d].area < rng.lo || dt[d].area > rng.hi))
              ev.det_ignore[t * D + d] = 1;
      }

      // accumulate(): all images of this category and area range together.
      std::vector<double> scores;
      std::vector<std::pair<int, int>> owner;  // (image, det) per concatenated entry
      int npig = 0;
      bool any = false;
      for (int i = 0; i < I; ++i) {
        const ImageEval &ev = evals[i];
        if (!ev.present) continue;
        any = true;
        const int n = std::min(ev.num_dets, params.max_dets);
        for (int d = 0; d < n; ++d) {
          scores.push_back(ev.det_scores[d]);
          owner.emplace_back(i, d);
        }
        for (char g : ev.gt_ignore) npig += g == 0;
      }
      if (!any || npig == 0) continue;
      if (a == 0 && k == 0) {
        result.num_scored_gt = npig;
        result.num_detections = static_cast<int>(scores.size());
      }
      const std::vector<int> inds = order_by_score(scores);
      std::vector<double> sorted_scores;
      for (int idx : inds) sorted_scores.push_back(scores[idx]);
      const size_t nd = inds.size();
      for (int t = 0; t < T; ++t) {
        std::vector<double> rc(nd), pr(nd);
        double tp = 0, fp = 0;
        for (size_t j = 0; j < nd; ++j) {
          const ImageEval &ev = evals[owner[inds[j]].first];
          const size_t D = ev.num_dets;
          const size_t d = owner[inds[j]].second;
          const bool matched = ev.det_matches[t * D + d] != 0;
          const bool ignored = ev.det_ignore[t * D + d] != 0;
          if (matched && !ignored) tp += 1;
          if (!matched && !ignored) fp += 1;
          rc[j] = tp / npig;
          pr[j] = tp / (fp + tp + kEps);
        }
        result.recall[(static_cast<size_t>(t) * K + k) * A + a] = nd ? rc[nd - 1] : 0.0;
        // Precision envelope: make it non-increasing from the right.
        for (size_t j = nd; j-- > 1;)
          if (pr[j] > pr[j - 1]) pr[j - 1] = pr[j];
        for (int r = 0; r < Rn; ++r) {
          // searchsorted(rc, recThr, side='left'): first j with rc[j] >= thr.
          const size_t j = static_cast<size_t>(
              std::lower_bound(rc.begin(), rc.end(), params.recall_thresholds[r]) - rc.begin());
          // Past the last recall reached, precision stays 0.
          const double q = j < nd ? pr[j] : 0.0;
          result.precision[((static_cast<size_t>(t) * Rn + r) * K + k) * A + a] = q;
        }
      }
    }
  }

  // summarize(): mean over the entries that exist (> -1), -1 if none.
  auto summarize = [&](bool ap, std::optional<double> iou_thr, const std::string &area) {
    int a = -1;
    for (int i = 0; i < A; ++i)
      if (params.area_ranges[i].label == area) a = i;
    double sum = 0;
    int n = 0;
    for (int t = 0; t < T && a >= 0; ++t) {
      if (iou_thr && params.iou_thresholds[t] != *iou_thr) continue;
      for (int k = 0; k < K; ++k) {
        if (ap) {
          for (int r = 0; r < Rn; ++r) {
            double v = result.precision_at(t, r, k, a);
            if (v > -1) {
              sum += v;
              ++n;
            }
          }
        } else {
          double v = result.recall_at(t, k, a);
          if (v > -1) {
            sum += v;
            ++n;
          }
        }
      }
    }
    return n ? sum / n : -1.0;
  };
  result.stats[kAP] = summarize(true, std::nullopt, "all");
  result.stats[kAP50] = summarize(true, .5, "all");
  result.stats[kAP75] = summarize(true, .75, "all");
  result.stats[kAPm] = summarize(true, std::nullopt, "medium");
  result.stats[kAPl] = summarize(true, std::nullopt, "large");
  result.stats[kAR] = summarize(false, std::nullopt, "all");
  result.stats[kAR50] = summarize(false, .5, "all");
  result.stats[kAR75] = summarize(false, .75, "all");
  result.stats[kARm] = summarize(false, std::nullopt, "medium");
  result.stats[kARl] = summarize(false, std::nullopt, "large");
  return R::success(std::move(result));
}

std::string format_summary(const EvalResult &result) {
  struct Line {
    bool ap;
    const char *iou;
    const char *area;
  };
  static const Line kLines[kNumStats] = {
      {true, "0.50:0.95", "all"},    {true, "0.50", "all"},        {true, "0.75", "all"},
      {true, "0.50:0.95", "medium"}, {true, "0.50:0.95", "large"}, {false, "0.50:0.95", "all"},
      {false, "0.50", "all"},        {false, "0.75", "all"},       {false, "0.50:0.95", "medium"},
      {false, "0.50:0.95", "large"}};
  std::string out;
  for (int i = 0; i < kNumStats; ++i) {
    char buf[160];
    std::snprintf(buf, sizeof buf, " %-18s %s @[ IoU=%-9s | area=%6s | maxDets=%3d ] = %0.3f\n",
                  kLines[i].ap ? "Average Precision" : "Average Recall",
                  kLines[i].ap ? "(AP)" : "(AR)", kLines[i].iou, kLines[i].area,
                  result.params.max_dets, result.stats[i]);
    out += buf;
  }
  return out;
}

}  // namespace pose::eval
