// GstPoseMeta, GstPoseLayout and GstPoseKeypoint: registration, storage and
// accessors.
//
// The meta is a C struct with a private pointer to C++ storage (PoseMetaPriv),
// created in init and deleted in free, so vectors and the layout reference are
// released on every path a GstMeta can die by. Layouts are immutable and
// shared between copies of a meta (ref-counted), because every frame of a
// stream uses the same one.
#include "gst/pose/pose_meta.h"

#include <gst/video/video.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include "pose/geometry.h"
#include "pose/models.h"

// ---- GstPoseKeypoint -------------------------------------------------------

GstPoseKeypoint *gst_pose_keypoint_copy(const GstPoseKeypoint *keypoint) {
  g_return_val_if_fail(keypoint != nullptr, nullptr);
  auto *copy = g_new(GstPoseKeypoint, 1);
  *copy = *keypoint;
  return copy;
}

void gst_pose_keypoint_free(GstPoseKeypoint *keypoint) { g_free(keypoint); }

G_DEFINE_BOXED_TYPE(GstPoseKeypoint, gst_pose_keypoint, gst_pose_keypoint_copy,
                    gst_pose_keypoint_free)

// ---- GstPoseLayout ----------------------------------------------------------

struct _GstPoseLayout {
  std::atomic<int> refcount{1};
  std::string name;
  std::vector<std::string> keypoint_names;
  std::vector<std::array<guint, 2>> pairs;
  bool builtin = false;
  GstPoseModelType model_type = GST_POSE_MODEL_TYPE_COCO_18;
};

G_DEFINE_BOXED_TYPE(GstPoseLayout, gst_pose_layout, gst_pose_layout_ref, gst_pose_layout_unref)

GstPoseLayout *gst_pose_layout_ref(GstPoseLayout *layout) {
  g_return_val_if_fail(layout != nullptr, nullptr);
  layout->refcount.fetch_add(1, std::memory_order_relaxed);
  return layout;
}

void gst_pose_layout_unref(GstPoseLayout *layout) {
  if (!layout) return;
  if (layout->refcount.fetch_sub(1, std::memory_order_acq_rel) == 1) delete layout;
}

static GstPoseLayout *layout_from_def(const pose::ModelDef &def) {
  auto *layout = new GstPoseLayout;
  layout->name = std::string(def.name);
  for (std::string_view n : def.part_names) layout->keypoint_names.emplace_back(n);
  // The pairs users draw: OpenPose's render pairs, which leave out the
  // redundant ear-shoulder limbs that only help the association.
  for (const auto &p : def.render_pairs)
    layout->pairs.push_back({static_cast<guint>(p[0]), static_cast<guint>(p[1])});
  layout->builtin = true;
  layout->model_type = static_cast<GstPoseModelType>(def.type);
  return layout;
}

GstPoseLayout *gst_pose_layout_new_from_model(GstPoseModelType model_type) {
  const int t = static_cast<int>(model_type);
  if (t < 0 || t >= static_cast<int>(pose::all_models().size())) return nullptr;
  return layout_from_def(pose::model_def(static_cast<pose::ModelType>(t)));
}

GstPoseLayout *gst_pose_layout_new_from_name(const gchar *name) {
  g_return_val_if_fail(name != nullptr, nullptr);
  const auto type = pose::model_type_from_name(name);
  if (!type) return nullptr;
  return layout_from_def(pose::model_def(*type));
}

GstPoseLayout *gst_pose_layout_new_custom(const gchar *name, const gchar *const *keypoint_names,
                                          guint n_keypoints, const guint *pairs,
                                          guint n_pair_indices) {
  if (!name || !*name || n_keypoints == 0 || !keypoint_names) return nullptr;
  if (n_pair_indices % 2 != 0 || (n_pair_indices > 0 && !pairs)) return nullptr;
  auto *layout = new GstPoseLayout;
  layout->name = name;
  for (guint k = 0; k < n_keypoints; ++k) {
    if (!keypoint_names[k]) {
      delete layout;
      return nullptr;
    }
    layout->keypoint_names.emplace_back(keypoint_names[k]);
  }
  for (guint i = 0; i + 1 < n_pair_indices; i += 2) {
    if (pairs[i] >= n_keypoints || pairs[i + 1] >= n_keypoints) {
      delete layout;
      return nullptr;
    }
    layout->pairs.push_back({pairs[i], pairs[i + 1]});
  }
  return layout;
}

const gchar *gst_pose_layout_get_name(const GstPoseLayout *layout) {
  g_return_val_if_fail(layout != nullptr, nullptr);
  return layout->name.c_str();
}

gboolean gst_pose_layout_get_model_type(const GstPoseLayout *layout, GstPoseModelType *model_type) {
  g_return_val_if_fail(layout != nullptr, FALSE);
  if (!layout->builtin) return FALSE;
  if (model_type) *model_type = layout->model_type;
  return TRUE;
}

guint gst_pose_layout_get_n_keypoints(const GstPoseLayout *layout) {
  g_return_val_if_fail(layout != nullptr, 0);
  return static_cast<guint>(layout->keypoint_names.size());
}

const gchar *gst_pose_layout_get_keypoint_name(const GstPoseLayout *layout, guint index) {
  g_return_val_if_fail(layout != nullptr, nullptr);
  if (index >= layout->keypoint_names.size()) return nullptr;
  return layout->keypoint_names[index].c_str();
}

gint gst_pose_layout_find_keypoint(const GstPoseLayout *layout, const gchar *name) {
  g_return_val_if_fail(layout != nullptr, -1);
  if (!name) return -1;
  for (size_t k = 0; k < layout->keypoint_names.size(); ++k)
    if (layout->keypoint_names[k] == name) return static_cast<gint>(k);
  return -1;
}

guint gst_pose_layout_get_n_pairs(const GstPoseLayout *layout) {
  g_return_val_if_fail(layout != nullptr, 0);
  return static_cast<guint>(layout->pairs.size());
}

gboolean gst_pose_layout_get_pair(const GstPoseLayout *layout, guint index, guint *keypoint_a,
                                  guint *keypoint_b) {
  g_return_val_if_fail(layout != nullptr, FALSE);
  if (index >= layout->pairs.size()) return FALSE;
  if (keypoint_a) *keypoint_a = layout->pairs[index][0];
  if (keypoint_b) *keypoint_b = layout->pairs[index][1];
  return TRUE;
}

// ---- GstPoseMeta --------------------------------------------------------------

namespace {

struct PersonRecord {
  gint id = -1;
  gfloat score = 0;
  // The summed part and limb scores, when the producer gave them
  // (gst_pose_meta_set_person_score_sum); otherwise derived from score.
  bool has_score_sum = false;
  gfloat score_sum = 0;
  gfloat bbox_x = 0, bbox_y = 0, bbox_w = 0, bbox_h = 0;
  std::vector<GstPoseKeypoint> keypoints;
  bool predicted = false;
  std::vector<GstPoseKeypoint> raw_keypoints;  // empty: none kept
  // Hands and face (GstPoseKeypointSet order); empty: not found or not asked.
  std::array<std::vector<GstPoseKeypoint>, 3> sets;
};

struct PoseMetaPriv {
  GstPoseLayout *layout = nullptr;  // owned reference
  guint width = 0, height = 0;
  std::vector<PersonRecord> people;

  ~PoseMetaPriv() { gst_pose_layout_unref(layout); }
  size_t n_keypoints() const { return layout ? layout->keypoint_names.size() : 0; }
};

PoseMetaPriv *priv_of(const GstPoseMeta *meta) { return static_cast<PoseMetaPriv *>(meta->priv); }

const PersonRecord *person_of(const GstPoseMeta *meta, guint person) {
  const PoseMetaPriv *p = priv_of(meta);
  return person < p->people.size() ? &p->people[person] : nullptr;
}

PersonRecord *person_of(GstPoseMeta *meta, guint person) {
  PoseMetaPriv *p = priv_of(meta);
  return person < p->people.size() ? &p->people[person] : nullptr;
}

gboolean pose_meta_init(GstMeta *meta, gpointer /*params*/, GstBuffer * /*buffer*/) {
  auto *m = reinterpret_cast<GstPoseMeta *>(meta);
  m->priv = new PoseMetaPriv;
  return TRUE;
}

void pose_meta_free(GstMeta *meta, GstBuffer * /*buffer*/) {
  auto *m = reinterpret_cast<GstPoseMeta *>(meta);
  delete priv_of(m);
  m->priv = nullptr;
}

GstPoseMeta *pose_meta_copy_to(GstBuffer *dest, const GstPoseMeta *src) {
  const PoseMetaPriv *s = priv_of(src);
  GstPoseMeta *d = gst_buffer_add_pose_meta(dest, s->layout, s->width, s->height);
  if (!d) return nullptr;
  priv_of(d)->people = s->people;
  return d;
}

// Plain multiplication (x' = x * out / in), not the pixel-centre mapping
// (x' = (x + 0.5) * out / in - 0.5): the documented contract of this meta is
// that a point at (10, 20) on 100x100 is at (20, 40) on 200x200, the same
// convention as the box (whose corners scale exactly under it). The difference
// is (s - 1) / 2 pixels for a scale s; docs/METADATA.md says so.
void scale_people(PoseMetaPriv *p, double sx, double sy) {
  for (PersonRecord &r : p->people) {
    r.bbox_x = static_cast<gfloat>(r.bbox_x * sx);
    r.bbox_y = static_cast<gfloat>(r.bbox_y * sy);
    r.bbox_w = static_cast<gfloat>(r.bbox_w * sx);
    r.bbox_h = static_cast<gfloat>(r.bbox_h * sy);
    for (auto *kps : {&r.keypoints, &r.raw_keypoints, &r.sets[0], &r.sets[1], &r.sets[2]})
      for (GstPoseKeypoint &kp : *kps) {
        if (!kp.visible) continue;
        kp.x = static_cast<gfloat>(kp.x * sx);
        kp.y = static_cast<gfloat>(kp.y * sy);
      }
  }
}

gboolean pose_meta_transform(GstBuffer *dest, GstMeta *meta, GstBuffer * /*buffer*/, GQuark type,
                             gpointer data) {
  const auto *src = reinterpret_cast<const GstPoseMeta *>(meta);
  if (GST_META_TRANSFORM_IS_COPY(type)) {
    auto *copy = static_cast<GstMetaTransformCopy *>(data);
    // A region copy (a sub-buffer: payloaders, parsers) no longer is the frame
    // the coordinates refer to: skip it. TRUE, as upstream's metas return for
    // copies they leave out (GstVideoRegionOfInterestMeta): FALSE makes
    // GstBuffer log an ERROR for every packet.
    if (copy->region) return TRUE;
    return pose_meta_copy_to(dest, src) != nullptr;
  }
  if (GST_VIDEO_META_TRANSFORM_IS_SCALE(type)) {
    auto *trans = static_cast<GstVideoMetaTransform *>(data);
    const int in_w = GST_VIDEO_INFO_WIDTH(trans->in_info);
    const int in_h = GST_VIDEO_INFO_HEIGHT(trans->in_info);
    const int out_w = GST_VIDEO_INFO_WIDTH(trans->out_info);
    const int out_h = GST_VIDEO_INFO_HEIGHT(trans->out_info);
    if (in_w <= 0 || in_h <= 0 || out_w <= 0 || out_h <= 0) return TRUE;  // nothing to map: skip
    GstPoseMeta *d = pose_meta_copy_to(dest, src);
    if (!d) return FALSE;
    const double sx = static_cast<double>(out_w) / in_w;
    const double sy = static_cast<double>(out_h) / in_h;
    PoseMetaPriv *p = priv_of(d);
    scale_people(p, sx, sy);
    // The meta's own frame size normally equals in_info; if it does not (the
    // meta refers to another size), it is scaled by the same ratio.
    p->width = static_cast<guint>(std::lround(p->width * sx));
    p->height = static_cast<guint>(std::lround(p->height * sy));
    return TRUE;
  }
  // Crops, flips, rotations and transforms unknown to us would silently put
  // keypoints in the wrong place, so the meta is not copied for them (quietly:
  // TRUE means "handled", as for a region copy).
  return TRUE;
}

}  // namespace

GType gst_pose_meta_api_get_type(void) {
  static gsize type_id = 0;
  // No colorspace tag: videoconvert keeps the meta. Size and orientation tags:
  // geometry-changing elements must transform it or drop it.
  static const gchar *tags[] = {GST_META_TAG_VIDEO_STR, GST_META_TAG_VIDEO_SIZE_STR,
                                GST_META_TAG_VIDEO_ORIENTATION_STR, nullptr};
  if (g_once_init_enter(&type_id)) {
    GType t = gst_meta_api_type_register("GstPoseMetaAPI", tags);
    g_once_init_leave(&type_id, t);
  }
  return static_cast<GType>(type_id);
}

const GstMetaInfo *gst_pose_meta_get_info(void) {
  static const GstMetaInfo *info = nullptr;
  if (g_once_init_enter(&info)) {
    const GstMetaInfo *mi =
        gst_meta_register(GST_POSE_META_API_TYPE, "GstPoseMeta", sizeof(GstPoseMeta),
                          pose_meta_init, pose_meta_free, pose_meta_transform);
    g_once_init_leave(&info, mi);
  }
  return info;
}

GstPoseMeta *gst_buffer_add_pose_meta(GstBuffer *buffer, GstPoseLayout *layout, guint width,
                                      guint height) {
  g_return_val_if_fail(GST_IS_BUFFER(buffer), nullptr);
  g_return_val_if_fail(layout != nullptr, nullptr);
  auto *meta =
      reinterpret_cast<GstPoseMeta *>(gst_buffer_add_meta(buffer, GST_POSE_META_INFO, nullptr));
  if (!meta) return nullptr;
  PoseMetaPriv *p = priv_of(meta);
  p->layout = gst_pose_layout_ref(layout);
  p->width = width;
  p->height = height;
  return meta;
}

GstPoseMeta *gst_buffer_add_pose_meta_from_name(GstBuffer *buffer, const gchar *layout_name,
                                                guint width, guint height) {
  g_return_val_if_fail(GST_IS_BUFFER(buffer), nullptr);
  g_return_val_if_fail(layout_name != nullptr, nullptr);
  GstPoseLayout *layout = gst_pose_layout_new_from_name(layout_name);
  if (!layout) return nullptr;
  GstPoseMeta *meta = gst_buffer_add_pose_meta(buffer, layout, width, height);
  gst_pose_layout_unref(layout);
  return meta;
}

GstPoseMeta *gst_buffer_get_pose_meta(GstBuffer *buffer) {
  g_return_val_if_fail(GST_IS_BUFFER(buffer), nullptr);
  return reinterpret_cast<GstPoseMeta *>(gst_buffer_get_meta(buffer, GST_POSE_META_API_TYPE));
}

GstPoseLayout *gst_pose_meta_get_layout(const GstPoseMeta *meta) {
  g_return_val_if_fail(meta != nullptr, nullptr);
  return priv_of(meta)->layout;
}

const gchar *gst_pose_meta_get_layout_name(const GstPoseMeta *meta) {
  g_return_val_if_fail(meta != nullptr, nullptr);
  return gst_pose_layout_get_name(priv_of(meta)->layout);
}

guint gst_pose_meta_get_n_keypoints(const GstPoseMeta *meta) {
  g_return_val_if_fail(meta != nullptr, 0);
  return static_cast<guint>(priv_of(meta)->n_keypoints());
}

const gchar *gst_pose_meta_get_keypoint_name(const GstPoseMeta *meta, guint index) {
  g_return_val_if_fail(meta != nullptr, nullptr);
  return gst_pose_layout_get_keypoint_name(priv_of(meta)->layout, index);
}

guint gst_pose_meta_get_n_pairs(const GstPoseMeta *meta) {
  g_return_val_if_fail(meta != nullptr, 0);
  return gst_pose_layout_get_n_pairs(priv_of(meta)->layout);
}

gboolean gst_pose_meta_get_pair(const GstPoseMeta *meta, guint index, guint *keypoint_a,
                                guint *keypoint_b) {
  g_return_val_if_fail(meta != nullptr, FALSE);
  return gst_pose_layout_get_pair(priv_of(meta)->layout, index, keypoint_a, keypoint_b);
}

guint gst_pose_meta_get_width(const GstPoseMeta *meta) {
  g_return_val_if_fail(meta != nullptr, 0);
  return priv_of(meta)->width;
}

guint gst_pose_meta_get_height(const GstPoseMeta *meta) {
  g_return_val_if_fail(meta != nullptr, 0);
  return priv_of(meta)->height;
}

void gst_pose_meta_set_frame_size(GstPoseMeta *meta, guint width, guint height) {
  g_return_if_fail(meta != nullptr);
  priv_of(meta)->width = width;
  priv_of(meta)->height = height;
}

void gst_pose_meta_scale(GstPoseMeta *meta, guint width, guint height) {
  g_return_if_fail(meta != nullptr);
  g_return_if_fail(width > 0 && height > 0);
  PoseMetaPriv *p = priv_of(meta);
  if (p->width > 0 && p->height > 0)
    scale_people(p, static_cast<double>(width) / p->width, static_cast<double>(height) / p->height);
  p->width = width;
  p->height = height;
}

guint gst_pose_meta_get_n_people(const GstPoseMeta *meta) {
  g_return_val_if_fail(meta != nullptr, 0);
  return static_cast<guint>(priv_of(meta)->people.size());
}

guint gst_pose_meta_add_person(GstPoseMeta *meta, gint id, gfloat score) {
  g_return_val_if_fail(meta != nullptr, 0);
  PoseMetaPriv *p = priv_of(meta);
  PersonRecord r;
  r.id = id;
  r.score = score;
  r.keypoints.assign(p->n_keypoints(), GstPoseKeypoint{0.f, 0.f, 0.f, FALSE});
  p->people.push_back(std::move(r));
  return static_cast<guint>(p->people.size() - 1);
}

gboolean gst_pose_meta_remove_person(GstPoseMeta *meta, guint person) {
  g_return_val_if_fail(meta != nullptr, FALSE);
  PoseMetaPriv *p = priv_of(meta);
  if (person >= p->people.size()) return FALSE;
  p->people.erase(p->people.begin() + person);
  return TRUE;
}

void gst_pose_meta_clear_people(GstPoseMeta *meta) {
  g_return_if_fail(meta != nullptr);
  priv_of(meta)->people.clear();
}

gint gst_pose_meta_get_person_id(const GstPoseMeta *meta, guint person) {
  g_return_val_if_fail(meta != nullptr, -1);
  const PersonRecord *r = person_of(meta, person);
  return r ? r->id : -1;
}

gboolean gst_pose_meta_set_person_id(GstPoseMeta *meta, guint person, gint id) {
  g_return_val_if_fail(meta != nullptr, FALSE);
  PersonRecord *r = person_of(meta, person);
  if (!r) return FALSE;
  r->id = id;
  return TRUE;
}

gboolean gst_pose_meta_get_person_predicted(const GstPoseMeta *meta, guint person) {
  g_return_val_if_fail(meta != nullptr, FALSE);
  const PersonRecord *r = person_of(meta, person);
  return r && r->predicted ? TRUE : FALSE;
}

gboolean gst_pose_meta_set_person_predicted(GstPoseMeta *meta, guint person, gboolean predicted) {
  g_return_val_if_fail(meta != nullptr, FALSE);
  PersonRecord *r = person_of(meta, person);
  if (!r) return FALSE;
  r->predicted = predicted != FALSE;
  return TRUE;
}

const GstPoseKeypoint *gst_pose_meta_get_raw_keypoints(const GstPoseMeta *meta, guint person,
                                                       guint *n_keypoints) {
  g_return_val_if_fail(meta != nullptr, nullptr);
  const PersonRecord *r = person_of(meta, person);
  const bool have = r && !r->raw_keypoints.empty();
  if (n_keypoints) *n_keypoints = have ? static_cast<guint>(r->raw_keypoints.size()) : 0;
  return have ? r->raw_keypoints.data() : nullptr;
}

gboolean gst_pose_meta_set_raw_keypoints(GstPoseMeta *meta, guint person,
                                         const GstPoseKeypoint *keypoints, guint n_keypoints) {
  g_return_val_if_fail(meta != nullptr, FALSE);
  PersonRecord *r = person_of(meta, person);
  if (!r) return FALSE;
  if (!keypoints) {
    if (n_keypoints != 0) return FALSE;
    r->raw_keypoints.clear();
    return TRUE;
  }
  if (n_keypoints != r->keypoints.size()) return FALSE;
  r->raw_keypoints.assign(keypoints, keypoints + n_keypoints);
  for (GstPoseKeypoint &k : r->raw_keypoints) k.visible = k.visible ? TRUE : FALSE;
  return TRUE;
}

gfloat gst_pose_meta_get_person_score(const GstPoseMeta *meta, guint person) {
  g_return_val_if_fail(meta != nullptr, 0.f);
  const PersonRecord *r = person_of(meta, person);
  return r ? r->score : 0.f;
}

gboolean gst_pose_meta_set_person_score(GstPoseMeta *meta, guint person, gfloat score) {
  g_return_val_if_fail(meta != nullptr, FALSE);
  PersonRecord *r = person_of(meta, person);
  if (!r) return FALSE;
  r->score = score;
  return TRUE;
}

namespace {

guint count_visible(const PersonRecord &r) {
  guint n = 0;
  for (const GstPoseKeypoint &k : r.keypoints) n += k.visible ? 1 : 0;
  return n;
}

}  // namespace

gfloat gst_pose_meta_get_person_score_sum(const GstPoseMeta *meta, guint person) {
  g_return_val_if_fail(meta != nullptr, 0.f);
  const PersonRecord *r = person_of(meta, person);
  if (!r) return 0.f;
  if (r->has_score_sum) return r->score_sum;
  return static_cast<gfloat>(static_cast<double>(r->score) * count_visible(*r));
}

gboolean gst_pose_meta_set_person_score_sum(GstPoseMeta *meta, guint person, gfloat score_sum) {
  g_return_val_if_fail(meta != nullptr, FALSE);
  PersonRecord *r = person_of(meta, person);
  if (!r) return FALSE;
  r->has_score_sum = true;
  r->score_sum = score_sum;
  return TRUE;
}

gfloat gst_pose_meta_get_person_openpose_score(const GstPoseMeta *meta, guint person) {
  g_return_val_if_fail(meta != nullptr, 0.f);
  const PoseMetaPriv *p = priv_of(meta);
  const PersonRecord *r = person_of(meta, person);
  if (!r || !p->layout) return 0.f;
  // OpenPose divides by the model's parts plus the limbs the association
  // scores (the redundant ear-shoulder limbs included: 18 + 19 for COCO-18),
  // a constant per model; a custom layout has no such table, its pairs count.
  double denom = static_cast<double>(p->n_keypoints()) + p->layout->pairs.size();
  GstPoseModelType model_type;
  if (gst_pose_layout_get_model_type(p->layout, &model_type)) {
    const pose::ModelDef &def = pose::model_def(static_cast<pose::ModelType>(model_type));
    denom = def.num_parts() + static_cast<double>(def.limbs.size());
  }
  const double sum = r->has_score_sum ? static_cast<double>(r->score_sum)
                                      : static_cast<double>(r->score) * count_visible(*r);
  return denom > 0 ? static_cast<gfloat>(sum / denom) : 0.f;
}

gboolean gst_pose_meta_get_person_bbox(const GstPoseMeta *meta, guint person, gfloat *x, gfloat *y,
                                       gfloat *width, gfloat *height) {
  g_return_val_if_fail(meta != nullptr, FALSE);
  const PersonRecord *r = person_of(meta, person);
  if (x) *x = r ? r->bbox_x : 0.f;
  if (y) *y = r ? r->bbox_y : 0.f;
  if (width) *width = r ? r->bbox_w : 0.f;
  if (height) *height = r ? r->bbox_h : 0.f;
  return r != nullptr;
}

gboolean gst_pose_meta_set_person_bbox(GstPoseMeta *meta, guint person, gfloat x, gfloat y,
                                       gfloat width, gfloat height) {
  g_return_val_if_fail(meta != nullptr, FALSE);
  PersonRecord *r = person_of(meta, person);
  if (!r) return FALSE;
  r->bbox_x = x;
  r->bbox_y = y;
  r->bbox_w = width;
  r->bbox_h = height;
  return TRUE;
}

gboolean gst_pose_meta_update_person_bbox(GstPoseMeta *meta, guint person) {
  g_return_val_if_fail(meta != nullptr, FALSE);
  PersonRecord *r = person_of(meta, person);
  if (!r) return FALSE;
  pose::PointBounds box;
  for (const GstPoseKeypoint &kp : r->keypoints) {
    if (kp.visible) box.add(kp.x, kp.y);
  }
  r->bbox_x = box.min_x;
  r->bbox_y = box.min_y;
  r->bbox_w = box.width();
  r->bbox_h = box.height();
  return TRUE;
}

gboolean gst_pose_meta_get_keypoint(const GstPoseMeta *meta, guint person, guint index,
                                    GstPoseKeypoint *keypoint) {
  g_return_val_if_fail(meta != nullptr, FALSE);
  g_return_val_if_fail(keypoint != nullptr, FALSE);
  const PersonRecord *r = person_of(meta, person);
  if (!r || index >= r->keypoints.size()) {
    *keypoint = GstPoseKeypoint{0.f, 0.f, 0.f, FALSE};
    return FALSE;
  }
  *keypoint = r->keypoints[index];
  return TRUE;
}

gboolean gst_pose_meta_set_keypoint(GstPoseMeta *meta, guint person, guint index,
                                    const GstPoseKeypoint *keypoint) {
  g_return_val_if_fail(meta != nullptr, FALSE);
  g_return_val_if_fail(keypoint != nullptr, FALSE);
  PersonRecord *r = person_of(meta, person);
  if (!r || index >= r->keypoints.size()) return FALSE;
  r->keypoints[index] = *keypoint;
  // gboolean is an int; keep it a clean 0/1 so comparisons and JSON agree.
  r->keypoints[index].visible = keypoint->visible ? TRUE : FALSE;
  return TRUE;
}

const GstPoseKeypoint *gst_pose_meta_get_keypoints(const GstPoseMeta *meta, guint person,
                                                   guint *n_keypoints) {
  g_return_val_if_fail(meta != nullptr, nullptr);
  const PersonRecord *r = person_of(meta, person);
  if (n_keypoints) *n_keypoints = r ? static_cast<guint>(r->keypoints.size()) : 0;
  return r ? r->keypoints.data() : nullptr;
}

gboolean gst_pose_meta_set_keypoints(GstPoseMeta *meta, guint person,
                                     const GstPoseKeypoint *keypoints, guint n_keypoints) {
  g_return_val_if_fail(meta != nullptr, FALSE);
  PersonRecord *r = person_of(meta, person);
  if (!r || n_keypoints != r->keypoints.size()) return FALSE;
  if (n_keypoints > 0 && !keypoints) return FALSE;
  for (guint k = 0; k < n_keypoints; ++k) {
    r->keypoints[k] = keypoints[k];
    r->keypoints[k].visible = keypoints[k].visible ? TRUE : FALSE;
  }
  return TRUE;
}

guint gst_pose_meta_get_n_visible_keypoints(const GstPoseMeta *meta, guint person) {
  g_return_val_if_fail(meta != nullptr, 0);
  const PersonRecord *r = person_of(meta, person);
  if (!r) return 0;
  return static_cast<guint>(std::count_if(r->keypoints.begin(), r->keypoints.end(),
                                          [](const GstPoseKeypoint &k) { return k.visible; }));
}

// ---- Hand and face keypoint sets ---------------------------------------------

GType gst_pose_keypoint_set_get_type(void) {
  static gsize type_id = 0;
  if (g_once_init_enter(&type_id)) {
    // Nicks are the gst-pose/1 JSON member names with '-' for '_'.
    static const GEnumValue values[] = {
        {GST_POSE_KEYPOINT_SET_HAND_LEFT, "The left hand, 21 keypoints", "hand-left"},
        {GST_POSE_KEYPOINT_SET_HAND_RIGHT, "The right hand, 21 keypoints", "hand-right"},
        {GST_POSE_KEYPOINT_SET_FACE, "The face, 70 keypoints (68 iBUG + 2 pupils)", "face"},
        {0, nullptr, nullptr},
    };
    GType t = g_enum_register_static("GstPoseKeypointSet", values);
    g_once_init_leave(&type_id, t);
  }
  return static_cast<GType>(type_id);
}

guint gst_pose_keypoint_set_get_n_keypoints(GstPoseKeypointSet set) {
  switch (set) {
    case GST_POSE_KEYPOINT_SET_HAND_LEFT:
    case GST_POSE_KEYPOINT_SET_HAND_RIGHT:
      return 21;
    case GST_POSE_KEYPOINT_SET_FACE:
      return 70;
  }
  return 0;
}

const GstPoseKeypoint *gst_pose_meta_get_person_keypoint_set(const GstPoseMeta *meta, guint person,
                                                             GstPoseKeypointSet set,
                                                             guint *n_keypoints) {
  g_return_val_if_fail(meta != nullptr, nullptr);
  const PersonRecord *r = person_of(meta, person);
  const int s = static_cast<int>(set);
  const bool have = r && s >= 0 && s < 3 && !r->sets[s].empty();
  if (n_keypoints) *n_keypoints = have ? static_cast<guint>(r->sets[s].size()) : 0;
  return have ? r->sets[s].data() : nullptr;
}

gboolean gst_pose_meta_set_person_keypoint_set(GstPoseMeta *meta, guint person,
                                               GstPoseKeypointSet set,
                                               const GstPoseKeypoint *keypoints,
                                               guint n_keypoints) {
  g_return_val_if_fail(meta != nullptr, FALSE);
  PersonRecord *r = person_of(meta, person);
  const guint expected = gst_pose_keypoint_set_get_n_keypoints(set);
  if (!r || expected == 0) return FALSE;
  std::vector<GstPoseKeypoint> &dst = r->sets[static_cast<int>(set)];
  if (!keypoints) {
    if (n_keypoints != 0) return FALSE;
    dst.clear();
    return TRUE;
  }
  if (n_keypoints != expected) return FALSE;
  dst.assign(keypoints, keypoints + n_keypoints);
  for (GstPoseKeypoint &k : dst) k.visible = k.visible ? TRUE : FALSE;
  return TRUE;
}
