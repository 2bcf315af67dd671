/* GstPoseTensorMeta: the raw output of a PAF network (heatmaps, background,
 * PAFs) attached by posepaf, with what is needed to map its cells back to the
 * frame. poseparse and poseoverlay read it; applications may too.
 */
#pragma once

#include <gst/gst.h>
#include <gst/pose/pose_prelude.h>
#include <gst/pose/pose_types.h>

G_BEGIN_DECLS

#define GST_POSE_TENSOR_META_API_TYPE (gst_pose_tensor_meta_api_get_type())
#define GST_POSE_TENSOR_META_INFO (gst_pose_tensor_meta_get_info())

typedef struct _GstPoseTensorMeta GstPoseTensorMeta;

/**
 * GstPoseTensorMeta:
 * @meta: parent #GstMeta
 * @model_type: which skeleton the channels follow
 * @channels: number of channels
 * @height: grid rows
 * @width: grid columns
 * @channel_stride: elements between channels
 * @row_stride: elements between rows
 * @col_stride: elements between columns
 * @data: the float tensor (owned through @bytes; read-only)
 * @bytes: the storage of @data (shared, ref-counted)
 * @scale_x: frame x = @scale_x * cell x + @offset_x, both in the pixel-centre
 *   convention (centres at integers; the half-pixel terms are in @offset_x)
 * @offset_x: see @scale_x
 * @scale_y: frame y = @scale_y * cell y + @offset_y
 * @offset_y: see @scale_y
 * @frame_width: width of the frame the transform maps to
 * @frame_height: height of the frame the transform maps to
 * @net_width: network input width
 * @net_height: network input height
 * @stride: network input pixels per output cell
 * @stale: %TRUE if the tensor was computed on an earlier frame (inference-interval)
 * @source_frame: index of the frame the network ran on
 *
 * Cell coordinates are continuous with cell centres at integers; frame pixel
 * centres are at integers too, the convention of GstPoseMeta's keypoints
 * (docs/METADATA.md, "Coordinates"; the derivation is in docs/ALGORITHM.md).
 * The meta's scale transform (videoscale) keeps that mapping exact:
 * scale' = scale * r, offset' = (offset + 0.5) * r - 0.5.
 */
struct _GstPoseTensorMeta {
  GstMeta meta;

  GstPoseModelType model_type;
  guint channels;
  guint height;
  guint width;
  gsize channel_stride;
  gsize row_stride;
  gsize col_stride;
  const gfloat *data;
  GBytes *bytes;

  gdouble scale_x;
  gdouble offset_x;
  gdouble scale_y;
  gdouble offset_y;
  guint frame_width;
  guint frame_height;
  guint net_width;
  guint net_height;
  gfloat stride;

  gboolean stale;
  guint64 source_frame;
};

GST_POSE_API
GType gst_pose_tensor_meta_api_get_type(void);
GST_POSE_API
const GstMetaInfo *gst_pose_tensor_meta_get_info(void);

/**
 * gst_buffer_add_pose_tensor_meta:
 * @buffer: a writable #GstBuffer
 * @bytes: (transfer none): CHW float32 data, channels * height * width floats
 * @model_type: the skeleton of the channels
 * @channels: channel count
 * @height: grid rows
 * @width: grid columns
 *
 * Adds a tensor meta with CHW strides and an identity transform; set the
 * transform and geometry fields afterwards.
 *
 * Returns: (transfer none) (nullable): the meta, or %NULL if @bytes is too small.
 */
GST_POSE_API
GstPoseTensorMeta *gst_buffer_add_pose_tensor_meta(GstBuffer *buffer, GBytes *bytes,
                                                   GstPoseModelType model_type, guint channels,
                                                   guint height, guint width);

/**
 * gst_buffer_get_pose_tensor_meta:
 * @buffer: a #GstBuffer
 *
 * Returns: (transfer none) (nullable): the tensor meta of @buffer, if any.
 */
GST_POSE_API
GstPoseTensorMeta *gst_buffer_get_pose_tensor_meta(GstBuffer *buffer);

G_END_DECLS
