// GType registration for the shared gst-pose enums.
#include "gst/pose/pose_types.h"

GType gst_pose_model_type_get_type(void) {
  static gsize type_id = 0;
  if (g_once_init_enter(&type_id)) {
    // Nicks are the model names pose::model_def() uses, so property values,
    // JSON and docs all spell a model the same way.
    static const GEnumValue values[] = {
        {GST_POSE_MODEL_TYPE_COCO_18, "COCO 18 keypoints (OpenPose COCO, tf-pose-estimation)",
         "coco-18"},
        {GST_POSE_MODEL_TYPE_BODY_25, "OpenPose BODY_25 (25 keypoints with MidHip and feet)",
         "body-25"},
        {GST_POSE_MODEL_TYPE_MPI_15, "MPI 15 keypoints", "mpi-15"},
        {0, nullptr, nullptr},
    };
    GType t = g_enum_register_static("GstPoseModelType", values);
    g_once_init_leave(&type_id, t);
  }
  return static_cast<GType>(type_id);
}
