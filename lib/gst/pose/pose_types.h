/* Shared enums of the gst-pose library. */
#pragma once

#include <glib-object.h>
#include <gst/pose/pose_prelude.h>

G_BEGIN_DECLS

/**
 * GstPoseModelType:
 * @GST_POSE_MODEL_TYPE_COCO_18: COCO 18 keypoints (OpenPose COCO, tf-pose-estimation)
 * @GST_POSE_MODEL_TYPE_BODY_25: OpenPose BODY_25 (with MidHip and feet)
 * @GST_POSE_MODEL_TYPE_MPI_15: MPI 15 keypoints
 *
 * The skeletons gst-pose knows. Values match pose::ModelType.
 */
typedef enum {
  GST_POSE_MODEL_TYPE_COCO_18 = 0,
  GST_POSE_MODEL_TYPE_BODY_25 = 1,
  GST_POSE_MODEL_TYPE_MPI_15 = 2,
} GstPoseModelType;

GST_POSE_API
GType gst_pose_model_type_get_type(void);
#define GST_POSE_TYPE_MODEL_TYPE (gst_pose_model_type_get_type())

G_END_DECLS
