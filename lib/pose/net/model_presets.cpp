#include "pose/net/model_presets.h"

#include <openssl/evp.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <tuple>

#include "gst_pose_config.h"
#include "pose/model_catalogue.h"
#include "pose/parse/parse.h"
#include "pose/io/regular_file.h"

namespace fs = std::filesystem;

namespace pose {
namespace {

constexpr std::string_view kPinto = "pinto-mobilenetv2-pose/";

struct Alias {
  std::string_view alias, target;
};
// Chosen by measurement by the rule of docs/ACCURACY.md, "Presets" (figures
// there and in docs/PERFORMANCE.md, "Models"): default = the most accurate
// configuration whose full pipeline keeps two thirds of the previous
// default's frame rate; accurate = the most accurate one at 2 fps or more;
// fast = the fastest whose pooled AP is at least the previous default's.
constexpr Alias kAliases[] = {
    {"default", "lightweight-openpose"},
    {"fast", "mobilenet-v2-small"},
    {"accurate", "lightweight-openpose-multiscale"},
};

constexpr std::string_view kLightweightOpenPose =
    "omz-human-pose-estimation-0001/FP16-INT8/human-pose-estimation-0001.xml";
// Lightweight OpenPose's parser thresholds, measured on the shared sets
// (docs/ACCURACY.md, "Lightweight OpenPose"): its heatmaps are sharper than the
// mobilenets', so a higher peak threshold and four parts per person.
constexpr PresetParseThresholds kLightweightOpenPoseParse = {0.1f, 0.05f, 0.75f, 4, -1.0f, -1};
// With two scales (the merged heatmaps are flatter) lower peak and PAF
// thresholds did better (docs/ACCURACY.md, "Presets").
constexpr PresetParseThresholds kMultiscaleParse = {0.05f, 0.01f, 0.75f, 4, -1.0f, -1};

std::string pinto(std::string_view file) { return std::string(kPinto) + std::string(file); }

}  // namespace

const std::vector<ModelPreset> &model_presets() {
  // string_views into these static strings stay valid for the program's life.
  static const std::string dm05 = pinto("mobilenet_v2_pose_dm05_368_432_weight_quant.tflite");
  static const std::string dm07 = pinto("mobilenet_v2_pose_dm07_368_432_weight_quant.tflite");
  static const std::string dm10 = pinto("mobilenet_v2_pose_dm10_368_432_weight_quant.tflite");
  static const std::string dm14 = pinto("mobilenet_v2_pose_dm14_368_432_weight_quant.tflite");
  static const std::string u14 = pinto("mobilenet_v2_1.4_224_uint8.tflite");
  static const std::vector<ModelPreset> table = {
      {"mobilenet-v2-small",
       "tf-pose-mobilenet-v2-small/graph_opt.pb",
       "tf-pose-estimation MobileNetV2 width 0.5, TensorFlow graph (Apache-2.0)",
       false,
       false,
       {}},
      {"mobilenet-v2-0.5",
       dm05,
       "PINTO MobileNetV2 width 0.5, TFLite, 8-bit weights (MIT)",
       false,
       false,
       {}},
      {"mobilenet-v2-0.75",
       dm07,
       "PINTO MobileNetV2 width 0.75, TFLite, 8-bit weights (MIT)",
       false,
       false,
       {}},
      {"mobilenet-v2-1.0",
       dm10,
       "PINTO MobileNetV2 width 1.0, TFLite, 8-bit weights (MIT)",
       false,
       false,
       {}},
      {"mobilenet-v2-1.4",
       dm14,
       "PINTO MobileNetV2 width 1.4, TFLite, 8-bit weights (MIT)",
       false,
       false,
       {}},
      // Its uint8 input claims -1..1 but the weights were trained on 0..255
      // (docs/TFLITE.md): read faithfully it finds nobody.
      {"mobilenet-v2-1.4-uint8",
       u14,
       "PINTO MobileNetV2 width 1.4, TFLite, fully quantized uint8 (MIT)",
       true,
       false,
       {}},
      // Osokin's Lightweight OpenPose as the Open Model Zoo's INT8 IR, its
      // activation FakeQuantize ranges kept (the oneDNN engine runs them as
      // INT8; OpenCV DNN emulates them as clamps and rounding): more pooled
      // AP than leaving them out (docs/ACCURACY.md, "Lightweight OpenPose").
      // First of the two, so model-file=<its .xml> gets it.
      {"lightweight-openpose", kLightweightOpenPose,
       "Lightweight OpenPose (Open Model Zoo human-pose-estimation-0001), OpenVINO IR INT8 "
       "(Apache-2.0)",
       false, true, kLightweightOpenPoseParse},
      // The same file with the FakeQuantize ranges left out (float inference):
      // less AP, but much faster on OpenCV DNN, which runs the emulation as
      // extra layers (docs/ACCURACY.md).
      {"lightweight-openpose-float", kLightweightOpenPose,
       "Lightweight OpenPose (Open Model Zoo human-pose-estimation-0001), OpenVINO IR INT8 "
       "weights, float activations (Apache-2.0)",
       false, false, kLightweightOpenPoseParse},
      // The INT8 preset taller and at two scales (544 and 408 high): more AP
      // at a third of the frame rate (docs/ACCURACY.md, "Presets").
      {"lightweight-openpose-multiscale", kLightweightOpenPose,
       "Lightweight OpenPose as lightweight-openpose, 544 high at two scales (unless net-height "
       "or scale-number are set)",
       false, true, kMultiscaleParse, 544, 2},
      // PINTO's mobilenet_v2_1.0_224_uint8.tflite is not offered: its
      // calibration clips every activation to [0, 6] and its heatmaps are
      // empty on any input (docs/TFLITE.md).
  };
  return table;
}

const std::vector<std::string_view> &model_alias_names() {
  static const std::vector<std::string_view> names = [] {
    std::vector<std::string_view> n;
    for (const Alias &a : kAliases) n.push_back(a.alias);
    return n;
  }();
  return names;
}

std::string_view resolve_model_alias(std::string_view name) {
  for (const Alias &a : kAliases)
    if (a.alias == name) return a.target;
  for (const ModelPreset &p : model_presets())
    if (p.name == name) return p.name;
  return {};
}

void apply_preset_parse(const PresetParseThresholds &t, ParseParams *p) {
  if (t.peak_threshold >= 0) p->peak_threshold = t.peak_threshold;
  if (t.paf_threshold >= 0) p->paf_threshold = t.paf_threshold;
  if (t.min_above_fraction >= 0) p->min_above_fraction = t.min_above_fraction;
  if (t.min_parts >= 0) p->min_parts = t.min_parts;
  if (t.min_score >= 0) p->min_score = t.min_score;
  if (t.refine_radius >= 0) p->refine_radius = t.refine_radius;
}

std::optional<ModelPreset> find_model_preset_for_file(std::string_view model_file) {
  for (const ModelPreset &p : model_presets()) {
    const std::string_view rel = p.relative_path;
    if (model_file.size() >= rel.size() &&
        model_file.substr(model_file.size() - rel.size()) == rel &&
        (model_file.size() == rel.size() || model_file[model_file.size() - rel.size() - 1] == '/'))
      return p;
  }
  return std::nullopt;
}

std::optional<ModelPreset> find_model_preset(std::string_view name) {
  const std::string_view target = resolve_model_alias(name);
  for (const ModelPreset &p : model_presets())
    if (p.name == target) return p;
  return std::nullopt;
}

const ModelPreset &default_model_preset() {
  static const ModelPreset preset = *find_model_preset("default");
  return preset;
}

namespace {
std::mutex g_installed_dir_lock;
std::string g_relocated_dir;  // set_installed_model_dir(); empty: the configured one only
}  // namespace

void set_installed_model_dir(std::string dir) {
  std::lock_guard<std::mutex> g(g_installed_dir_lock);
  g_relocated_dir = std::move(dir);
}

std::vector<std::string> model_search_dirs() {
  std::vector<std::string> dirs;
  // A search path, like GST_PLUGIN_PATH: "a:b" searches a, then b.
  if (const char *env = std::getenv("GST_POSE_MODEL_DIR"); env && *env) {
    std::string_view rest(env);
    while (!rest.empty()) {
      const size_t colon = rest.find(':');
      const std::string_view one = rest.substr(0, colon);
      if (!one.empty()) dirs.emplace_back(one);
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  {
    std::lock_guard<std::mutex> g(g_installed_dir_lock);
    if (!g_relocated_dir.empty() && g_relocated_dir != GST_POSE_INSTALLED_MODEL_DIR)
      dirs.push_back(g_relocated_dir);
  }
  dirs.emplace_back(GST_POSE_INSTALLED_MODEL_DIR);
  return dirs;
}

std::string find_model_file(std::string_view relative_path) {
  std::error_code ec;
  for (const auto &d : model_search_dirs()) {
    fs::path p = fs::path(d) / fs::path(std::string(relative_path));
    if (fs::exists(p, ec)) return p.string();
  }
  return {};
}

std::string default_model_path() { return find_model_file(default_model_preset().relative_path); }

std::string_view catalogued_sha256(std::string_view relative_path) {
  for (const CatalogueEntry &e : kModelCatalogue)
    if (relative_path == e.relative_path) return e.sha256;
  return {};
}

std::string file_sha256(const std::string &path, std::string *error) {
  EVP_MD_CTX *md = EVP_MD_CTX_new();
  bool ok = md && EVP_DigestInit_ex(md, EVP_sha256(), nullptr) == 1;
  std::string why;
  ok =
      ok && read_regular_file_chunks(
                path, [&](const char *p, std::size_t n) { return EVP_DigestUpdate(md, p, n) == 1; },
                &why);
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  ok = ok && EVP_DigestFinal_ex(md, digest, &len) == 1;
  EVP_MD_CTX_free(md);
  if (!ok) {
    *error = why.empty() ? "cannot hash \"" + path + "\"" : why;
    return {};
  }
  std::string hex;
  char two[3];
  for (unsigned int i = 0; i < len; ++i) {
    std::snprintf(two, sizeof two, "%02x", digest[i]);
    hex += two;
  }
  return hex;
}

namespace {

// The catalogue entry whose relative path `path` ends with (at a '/').
const CatalogueEntry *catalogue_entry_for(std::string_view path) {
  for (const CatalogueEntry &e : kModelCatalogue) {
    const std::string_view rel = e.relative_path;
    if (path.size() >= rel.size() && path.substr(path.size() - rel.size()) == rel &&
        (path.size() == rel.size() || path[path.size() - rel.size() - 1] == '/'))
      return &e;
  }
  return nullptr;
}

struct CheckedFile {
  off_t size;
  time_t mtime_s;
  long mtime_ns;
  bool operator==(const CheckedFile &o) const {
    return std::tie(size, mtime_s, mtime_ns) == std::tie(o.size, o.mtime_s, o.mtime_ns);
  }
};
std::mutex g_checked_lock;
std::map<std::string, CheckedFile> g_checked;  // files whose sum matched, as they were then

bool verify_one(const std::string &path, std::string *error) {
  const CatalogueEntry *e = catalogue_entry_for(path);
  if (!e) return true;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return true;  // missing: the loader says so
  const CheckedFile now{st.st_size, st.st_mtim.tv_sec, st.st_mtim.tv_nsec};
  {
    std::lock_guard<std::mutex> g(g_checked_lock);
    auto it = g_checked.find(path);
    if (it != g_checked.end() && it->second == now) return true;
  }
  std::string why;
  const std::string sum = file_sha256(path, &why);
  if (sum.empty()) {
    *error = "cannot check model file: " + why;
    return false;
  }
  if (sum != e->sha256) {
    *error = "model file \"" + path + "\" is damaged or not the catalogued " + e->relative_path +
             ": its sha256 is " + sum + ", the model catalogue's is " + e->sha256 +
             ". Install it again: scripts/fetch-model.sh in the source tree, or "
             "gst-pose-fetch-model for an installed gst-pose (both check the sum)";
    return false;
  }
  std::lock_guard<std::mutex> g(g_checked_lock);
  g_checked[path] = now;
  return true;
}

}  // namespace

bool verify_catalogued_model(const std::string &model_file, const std::string &model_config,
                             std::string *error) {
  if (!verify_one(model_file, error)) return false;
  if (!model_config.empty()) return verify_one(model_config, error);
  // OpenVINO IR: the weights sit next to the .xml with the same stem.
  const std::string xml = ".xml";
  if (model_file.size() > xml.size() &&
      model_file.compare(model_file.size() - xml.size(), xml.size(), xml) == 0)
    return verify_one(model_file.substr(0, model_file.size() - xml.size()) + ".bin", error);
  return true;
}

}  // namespace pose
