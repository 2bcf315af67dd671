// GstPoseTensorMeta: registration, init/free/transform and the buffer helpers.
//
// Tagged video + size + orientation like GstVideoRegionOfInterestMeta: the
// tensor describes image content, so elements that change geometry must either
// transform it (videoscale / videoconvertscale call our SCALE transform) or drop
// it; elements that only touch colours (videoconvert) keep it because there is
// no colorspace tag.
#include "gst/pose/pose_tensor_meta.h"

#include <gst/video/video.h>

GType gst_pose_tensor_meta_api_get_type(void) {
  static gsize type_id = 0;
  static const gchar *tags[] = {GST_META_TAG_VIDEO_STR, GST_META_TAG_VIDEO_SIZE_STR,
                                GST_META_TAG_VIDEO_ORIENTATION_STR, nullptr};
  if (g_once_init_enter(&type_id)) {
    GType t = gst_meta_api_type_register("GstPoseTensorMetaAPI", tags);
    g_once_init_leave(&type_id, t);
  }
  return static_cast<GType>(type_id);
}

static gboolean pose_tensor_meta_init(GstMeta *meta, gpointer /*params*/, GstBuffer * /*buffer*/) {
  auto *m = reinterpret_cast<GstPoseTensorMeta *>(meta);
  m->model_type = GST_POSE_MODEL_TYPE_COCO_18;
  m->channels = m->height = m->width = 0;
  m->channel_stride = m->row_stride = m->col_stride = 0;
  m->data = nullptr;
  m->bytes = nullptr;
  m->scale_x = m->scale_y = 1.0;
  m->offset_x = m->offset_y = 0.0;
  m->frame_width = m->frame_height = 0;
  m->net_width = m->net_height = 0;
  m->stride = 0.0f;
  m->stale = FALSE;
  m->source_frame = 0;
  return TRUE;
}

static void pose_tensor_meta_free(GstMeta *meta, GstBuffer * /*buffer*/) {
  auto *m = reinterpret_cast<GstPoseTensorMeta *>(meta);
  if (m->bytes) g_bytes_unref(m->bytes);
  m->bytes = nullptr;
  m->data = nullptr;
}

// Copies every field and shares the tensor storage (GBytes is immutable).
static GstPoseTensorMeta *pose_tensor_meta_copy_to(GstBuffer *dest, const GstPoseTensorMeta *src) {
  auto *d = reinterpret_cast<GstPoseTensorMeta *>(
      gst_buffer_add_meta(dest, GST_POSE_TENSOR_META_INFO, nullptr));
  if (!d) return nullptr;
  d->model_type = src->model_type;
  d->channels = src->channels;
  d->height = src->height;
  d->width = src->width;
  d->channel_stride = src->channel_stride;
  d->row_stride = src->row_stride;
  d->col_stride = src->col_stride;
  d->bytes = src->bytes ? g_bytes_ref(src->bytes) : nullptr;
  d->data = src->data;
  d->scale_x = src->scale_x;
  d->offset_x = src->offset_x;
  d->scale_y = src->scale_y;
  d->offset_y = src->offset_y;
  d->frame_width = src->frame_width;
  d->frame_height = src->frame_height;
  d->net_width = src->net_width;
  d->net_height = src->net_height;
  d->stride = src->stride;
  d->stale = src->stale;
  d->source_frame = src->source_frame;
  return d;
}

static gboolean pose_tensor_meta_transform(GstBuffer *dest, GstMeta *meta, GstBuffer * /*buffer*/,
                                           GQuark type, gpointer data) {
  const auto *src = reinterpret_cast<const GstPoseTensorMeta *>(meta);
  if (GST_META_TRANSFORM_IS_COPY(type)) {
    auto *copy = static_cast<GstMetaTransformCopy *>(data);
    // A region copy (a sub-buffer: payloaders, parsers) does not keep the frame
    // geometry: skip it quietly (TRUE, as GstVideoRegionOfInterestMeta does;
    // FALSE makes GstBuffer log an ERROR for every packet).
    if (copy->region) return TRUE;
    return pose_tensor_meta_copy_to(dest, src) != nullptr;
  }
  if (GST_VIDEO_META_TRANSFORM_IS_SCALE(type)) {
    auto *trans = static_cast<GstVideoMetaTransform *>(data);
    const int in_w = src->frame_width ? static_cast<int>(src->frame_width)
                                      : GST_VIDEO_INFO_WIDTH(trans->in_info);
    const int in_h = src->frame_height ? static_cast<int>(src->frame_height)
                                       : GST_VIDEO_INFO_HEIGHT(trans->in_info);
    const int out_w = GST_VIDEO_INFO_WIDTH(trans->out_info);
    const int out_h = GST_VIDEO_INFO_HEIGHT(trans->out_info);
    if (in_w <= 0 || in_h <= 0 || out_w <= 0 || out_h <= 0) return TRUE;  // nothing to map: skip
    GstPoseTensorMeta *d = pose_tensor_meta_copy_to(dest, src);
    if (!d) return FALSE;
    // Pixel-centre convention: the frame spans [-0.5, W - 0.5], so a point x
    // maps to (x + 0.5) * out / in - 0.5.
    const double sx = static_cast<double>(out_w) / in_w;
    const double sy = static_cast<double>(out_h) / in_h;
    d->scale_x = src->scale_x * sx;
    d->offset_x = (src->offset_x + 0.5) * sx - 0.5;
    d->scale_y = src->scale_y * sy;
    d->offset_y = (src->offset_y + 0.5) * sy - 0.5;
    d->frame_width = static_cast<guint>(out_w);
    d->frame_height = static_cast<guint>(out_h);
    return TRUE;
  }
  // Unknown transforms (crops, rotations, ...) would silently break the cell
  // -> frame mapping, so the meta is not copied (quietly, as above).
  return TRUE;
}

const GstMetaInfo *gst_pose_tensor_meta_get_info(void) {
  static const GstMetaInfo *info = nullptr;
  if (g_once_init_enter(&info)) {
    const GstMetaInfo *mi = gst_meta_register(GST_POSE_TENSOR_META_API_TYPE, "GstPoseTensorMeta",
                                              sizeof(GstPoseTensorMeta), pose_tensor_meta_init,
                                              pose_tensor_meta_free, pose_tensor_meta_transform);
    g_once_init_leave(&info, mi);
  }
  return info;
}

GstPoseTensorMeta *gst_buffer_add_pose_tensor_meta(GstBuffer *buffer, GBytes *bytes,
                                                   GstPoseModelType model_type, guint channels,
                                                   guint height, guint width) {
  g_return_val_if_fail(GST_IS_BUFFER(buffer), nullptr);
  g_return_val_if_fail(gst_buffer_is_writable(buffer), nullptr);
  g_return_val_if_fail(bytes != nullptr, nullptr);
  const guint64 needed = static_cast<guint64>(channels) * height * width * sizeof(gfloat);
  gsize size = 0;
  gconstpointer data = g_bytes_get_data(bytes, &size);
  if (channels == 0 || height == 0 || width == 0 || size < needed || data == nullptr)
    return nullptr;
  auto *m = reinterpret_cast<GstPoseTensorMeta *>(
      gst_buffer_add_meta(buffer, GST_POSE_TENSOR_META_INFO, nullptr));
  if (!m) return nullptr;
  m->model_type = model_type;
  m->channels = channels;
  m->height = height;
  m->width = width;
  m->col_stride = 1;
  m->row_stride = width;
  m->channel_stride = static_cast<gsize>(height) * width;
  m->bytes = g_bytes_ref(bytes);
  m->data = static_cast<const gfloat *>(data);
  return m;
}

GstPoseTensorMeta *gst_buffer_get_pose_tensor_meta(GstBuffer *buffer) {
  return reinterpret_cast<GstPoseTensorMeta *>(
      gst_buffer_get_meta(buffer, GST_POSE_TENSOR_META_API_TYPE));
}
