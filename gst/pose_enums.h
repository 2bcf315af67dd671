/* gst-pose: the static enum types of the elements, as plain C enums.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * glib-mkenums makes their GType registrations from this header
 * (gst/meson.build: pose_enum_types.{c,h} from pose_enum_types.{c,h}.in):
 * include "pose_enum_types.h" for gst_pose_..._get_type() and the
 * GST_TYPE_POSE_... macros.
 *
 * Each value names its nick (what launch lines and gst-inspect use) in the
 * annotation beside it, and its description (the GEnumValue's value_name,
 * gst-inspect's text) in a <VALUE>_DESC macro next to it: glib-mkenums has
 * no annotation for a description, and these texts are what users and the
 * element tables (docs/ELEMENTS.md) see, so they are kept as written here.
 * Type names, numbers, nicks and descriptions are public: launch lines,
 * saved pipelines and GI users depend on them.
 *
 * Not here: enums whose values are made at run time (posepaf's model list,
 * GstPosePafModel, from the preset catalogue) stay hand-registered.
 */
#pragma once

#include "gst/pose/pose_types.h"

/* --- posepaf ------------------------------------------------------------ */

/**
 * GstPosePafModelType:
 * @GST_POSE_PAF_MODEL_TYPE_AUTO: infer from the output channel count (57, 78, 44)
 * @GST_POSE_PAF_MODEL_TYPE_COCO_18: COCO 18 keypoints
 * @GST_POSE_PAF_MODEL_TYPE_BODY_25: OpenPose BODY_25
 * @GST_POSE_PAF_MODEL_TYPE_MPI_15: MPI 15 keypoints
 */
typedef enum {
  GST_POSE_PAF_MODEL_TYPE_AUTO = -1,                             /*< nick=auto >*/
  GST_POSE_PAF_MODEL_TYPE_COCO_18 = GST_POSE_MODEL_TYPE_COCO_18, /*< nick=coco-18 >*/
  GST_POSE_PAF_MODEL_TYPE_BODY_25 = GST_POSE_MODEL_TYPE_BODY_25, /*< nick=body-25 >*/
  GST_POSE_PAF_MODEL_TYPE_MPI_15 = GST_POSE_MODEL_TYPE_MPI_15,   /*< nick=mpi-15 >*/
} GstPosePafModelType;
#define GST_POSE_PAF_MODEL_TYPE_AUTO_DESC "Infer from the output channels"
#define GST_POSE_PAF_MODEL_TYPE_COCO_18_DESC "COCO 18 keypoints"
#define GST_POSE_PAF_MODEL_TYPE_BODY_25_DESC "OpenPose BODY_25"
#define GST_POSE_PAF_MODEL_TYPE_MPI_15_DESC "MPI 15 keypoints"

/**
 * GstPosePafDevice:
 * @GST_POSE_PAF_DEVICE_CPU: OpenCV DNN's CPU target
 * @GST_POSE_PAF_DEVICE_OPENCL: OpenCV DNN's OpenCL target
 *
 * The values of posepaf's dnn-target (and of its deprecated alias device).
 * The type keeps its first name: launch lines and GI users name it.
 */
typedef enum {
  GST_POSE_PAF_DEVICE_CPU = 0,    /*< nick=cpu >*/
  GST_POSE_PAF_DEVICE_OPENCL = 1, /*< nick=opencl >*/
} GstPosePafDevice;
#define GST_POSE_PAF_DEVICE_CPU_DESC "OpenCV DNN CPU target"
#define GST_POSE_PAF_DEVICE_OPENCL_DESC "OpenCV DNN OpenCL target (PoCL CPU device if nothing else)"

/**
 * GstPosePafEngine:
 * @GST_POSE_PAF_ENGINE_AUTO: oneDNN when it can run the model, else OpenCV DNN
 * @GST_POSE_PAF_ENGINE_OPENCV: OpenCV DNN (the only engine for Caffe and ONNX)
 * @GST_POSE_PAF_ENGINE_ONEDNN: the oneDNN engine, or an error at start saying why not
 */
typedef enum {
  GST_POSE_PAF_ENGINE_AUTO = 0,   /*< nick=auto >*/
  GST_POSE_PAF_ENGINE_OPENCV = 1, /*< nick=opencv >*/
  GST_POSE_PAF_ENGINE_ONEDNN = 2, /*< nick=onednn >*/
} GstPosePafEngine;
#define GST_POSE_PAF_ENGINE_AUTO_DESC "oneDNN when it can run the model, else OpenCV DNN"
#define GST_POSE_PAF_ENGINE_OPENCV_DESC "OpenCV DNN"
#define GST_POSE_PAF_ENGINE_ONEDNN_DESC "oneDNN (CPU; TensorFlow, TFLite and OpenVINO IR models)"

/**
 * GstPosePafPrecision:
 * @GST_POSE_PAF_PRECISION_AUTO: int8 on oneDNN for a model whose quantisation is its
 *   arithmetic (model=lightweight-openpose, CPUs with AVX512-VNNI), fp32 otherwise
 * @GST_POSE_PAF_PRECISION_FP32: 32-bit float
 * @GST_POSE_PAF_PRECISION_BF16: bfloat16 (oneDNN, CPUs with AVX512-BF16)
 * @GST_POSE_PAF_PRECISION_INT8: 8-bit integer with the model's quantisation ranges (oneDNN, VNNI)
 */
typedef enum {
  GST_POSE_PAF_PRECISION_AUTO = 0, /*< nick=auto >*/
  GST_POSE_PAF_PRECISION_FP32 = 1, /*< nick=fp32 >*/
  GST_POSE_PAF_PRECISION_BF16 = 2, /*< nick=bf16 >*/
  GST_POSE_PAF_PRECISION_INT8 = 3, /*< nick=int8 >*/
} GstPosePafPrecision;
#define GST_POSE_PAF_PRECISION_AUTO_DESC "What the model was quantized for, else fp32"
#define GST_POSE_PAF_PRECISION_FP32_DESC "32-bit float"
#define GST_POSE_PAF_PRECISION_BF16_DESC "bfloat16 (oneDNN, AVX512-BF16)"
#define GST_POSE_PAF_PRECISION_INT8_DESC "8-bit integer with the model's ranges (oneDNN, VNNI)"

/**
 * GstPosePafResizeMode:
 * @GST_POSE_PAF_RESIZE_AUTO: what the model family was trained with
 * @GST_POSE_PAF_RESIZE_STRETCH: stretch to the net size (tf-pose)
 * @GST_POSE_PAF_RESIZE_LETTERBOX: keep the aspect, pad right and bottom (OpenPose)
 * @GST_POSE_PAF_RESIZE_LETTERBOX_CENTER: keep the aspect, pad evenly
 */
typedef enum {
  GST_POSE_PAF_RESIZE_AUTO = 0,             /*< nick=auto >*/
  GST_POSE_PAF_RESIZE_STRETCH = 1,          /*< nick=stretch >*/
  GST_POSE_PAF_RESIZE_LETTERBOX = 2,        /*< nick=letterbox >*/
  GST_POSE_PAF_RESIZE_LETTERBOX_CENTER = 3, /*< nick=letterbox-center >*/
} GstPosePafResizeMode;
#define GST_POSE_PAF_RESIZE_AUTO_DESC "What the model family was trained with"
#define GST_POSE_PAF_RESIZE_STRETCH_DESC "Stretch to the net size (tf-pose)"
#define GST_POSE_PAF_RESIZE_LETTERBOX_DESC "Keep aspect, pad right/bottom (OpenPose)"
#define GST_POSE_PAF_RESIZE_LETTERBOX_CENTER_DESC "Keep aspect, pad evenly"

/**
 * GstPosePafPixelScaling:
 * @GST_POSE_PAF_SCALING_AUTO: what the model family was trained with
 * @GST_POSE_PAF_SCALING_RAW: BGR 0..255 (tf-pose)
 * @GST_POSE_PAF_SCALING_OPENPOSE: BGR x/256 - 0.5 (OpenPose Caffe)
 */
typedef enum {
  GST_POSE_PAF_SCALING_AUTO = 0,     /*< nick=auto >*/
  GST_POSE_PAF_SCALING_RAW = 1,      /*< nick=raw >*/
  GST_POSE_PAF_SCALING_OPENPOSE = 2, /*< nick=openpose >*/
} GstPosePafPixelScaling;
#define GST_POSE_PAF_SCALING_AUTO_DESC "What the model family was trained with"
#define GST_POSE_PAF_SCALING_RAW_DESC "BGR 0..255 (tf-pose)"
#define GST_POSE_PAF_SCALING_OPENPOSE_DESC "BGR x/256 - 0.5 (OpenPose Caffe)"

/**
 * GstPosePafInputQuantization:
 * @GST_POSE_PAF_INPUT_QUANTIZATION_AUTO: what the model preset says; apply for a custom model-file
 * @GST_POSE_PAF_INPUT_QUANTIZATION_APPLY: feed the file's uint8/int8 input type, dequantised with
 *   its scale and zero point (what a TensorFlow Lite runtime computes)
 * @GST_POSE_PAF_INPUT_QUANTIZATION_IGNORE: feed the real pixel values straight to the float
 *   network, for files whose input quantisation does not match their training
 *
 * Only TensorFlow Lite models with a quantized input are affected.
 */
typedef enum {
  GST_POSE_PAF_INPUT_QUANTIZATION_AUTO = 0,   /*< nick=auto >*/
  GST_POSE_PAF_INPUT_QUANTIZATION_APPLY = 1,  /*< nick=apply >*/
  GST_POSE_PAF_INPUT_QUANTIZATION_IGNORE = 2, /*< nick=ignore >*/
} GstPosePafInputQuantization;
#define GST_POSE_PAF_INPUT_QUANTIZATION_AUTO_DESC "The model preset's choice; apply for model-file"
#define GST_POSE_PAF_INPUT_QUANTIZATION_APPLY_DESC "The file's input scale and zero point"
#define GST_POSE_PAF_INPUT_QUANTIZATION_IGNORE_DESC "Real pixel values into the float network"

/* --- poseparse ---------------------------------------------------------- */

/**
 * GstPoseParseDevice:
 * @GST_POSE_PARSE_DEVICE_CPU: the CPU path of the core library
 * @GST_POSE_PARSE_DEVICE_OPENCL: the OpenCL kernels (error at start-up without a device)
 * @GST_POSE_PARSE_DEVICE_AUTO: OpenCL on an OpenCL GPU, else the CPU (on CPU devices
 *   such as PoCL the CPU path is measured faster, see docs/OPENCL.md)
 */
typedef enum {
  GST_POSE_PARSE_DEVICE_CPU = 0,    /*< nick=cpu >*/
  GST_POSE_PARSE_DEVICE_OPENCL = 1, /*< nick=opencl >*/
  GST_POSE_PARSE_DEVICE_AUTO = 2,   /*< nick=auto >*/
} GstPoseParseDevice;
#define GST_POSE_PARSE_DEVICE_CPU_DESC "CPU"
#define GST_POSE_PARSE_DEVICE_OPENCL_DESC "OpenCL"
#define GST_POSE_PARSE_DEVICE_AUTO_DESC "OpenCL on a GPU, else CPU"

/* --- poseoverlay -------------------------------------------------------- */

/**
 * GstPoseOverlayColorBy:
 * @GST_POSE_OVERLAY_COLOR_BY_PART: OpenPose's colour per keypoint and limb
 * @GST_POSE_OVERLAY_COLOR_BY_ID: one colour per person id, the same for the
 *   same id on every frame (put posetrack before; untracked people, id -1,
 *   keep the part colours)
 */
typedef enum {
  GST_POSE_OVERLAY_COLOR_BY_PART = 0, /*< nick=part >*/
  GST_POSE_OVERLAY_COLOR_BY_ID = 1,   /*< nick=id >*/
} GstPoseOverlayColorBy;
#define GST_POSE_OVERLAY_COLOR_BY_PART_DESC "Per keypoint and limb (OpenPose)"
#define GST_POSE_OVERLAY_COLOR_BY_ID_DESC "Per person id"

/* --- posetrack ---------------------------------------------------------- */

/**
 * GstPoseTrackPredictWith:
 * @GST_POSE_TRACK_PREDICT_WITH_MOTION: the tracks' constant-velocity motion model
 * @GST_POSE_TRACK_PREDICT_WITH_OPTICAL_FLOW: the last detected keypoints carried to the frame
 *   by Lucas-Kanade optical flow on the pixels (a keypoint the flow loses, and frames whose
 *   format gives no grey image, use the motion model)
 *
 * How posetrack places people on frames the network skipped.
 */
typedef enum {
  GST_POSE_TRACK_PREDICT_WITH_MOTION = 0,       /*< nick=motion >*/
  GST_POSE_TRACK_PREDICT_WITH_OPTICAL_FLOW = 1, /*< nick=optical-flow >*/
} GstPoseTrackPredictWith;
#define GST_POSE_TRACK_PREDICT_WITH_MOTION_DESC "Constant-velocity motion model"
#define GST_POSE_TRACK_PREDICT_WITH_OPTICAL_FLOW_DESC "Lucas-Kanade optical flow on the frames"

/* --- posehand and poseface ---------------------------------------------- */

/**
 * GstPoseLandmarkEngine:
 * @GST_POSE_LANDMARK_ENGINE_OPENCV: OpenCV DNN (the default: measured faster on these small
 *   networks, docs/HANDS_FACES.md)
 * @GST_POSE_LANDMARK_ENGINE_ONEDNN: the oneDNN engine
 *
 * Which engine runs posehand's and poseface's network.
 */
typedef enum {
  GST_POSE_LANDMARK_ENGINE_OPENCV = 0, /*< nick=opencv >*/
  GST_POSE_LANDMARK_ENGINE_ONEDNN = 1, /*< nick=onednn >*/
} GstPoseLandmarkEngine;
#define GST_POSE_LANDMARK_ENGINE_OPENCV_DESC "OpenCV DNN"
#define GST_POSE_LANDMARK_ENGINE_ONEDNN_DESC "oneDNN"

/**
 * GstPoseHandModel:
 * @GST_POSE_HAND_MODEL_FULL: MediaPipe's full hand landmark model (about 61 M multiply-adds)
 * @GST_POSE_HAND_MODEL_LITE: MediaPipe's lite hand landmark model (about 46 M multiply-adds)
 *
 * Which hand landmark network posehand runs.
 */
typedef enum {
  GST_POSE_HAND_MODEL_FULL = 0, /*< nick=full >*/
  GST_POSE_HAND_MODEL_LITE = 1, /*< nick=lite >*/
} GstPoseHandModel;
#define GST_POSE_HAND_MODEL_FULL_DESC "MediaPipe hand landmark, full"
#define GST_POSE_HAND_MODEL_LITE_DESC "MediaPipe hand landmark, lite"

/* --- posemeta, poseimport -------------------------------------------------- */

/**
 * GstPoseMetaFormat:
 * @GST_POSE_META_FORMAT_JSON: gst-pose JSON lines, one object per frame
 * @GST_POSE_META_FORMAT_OPENPOSE: OpenPose --write_json, one file per frame
 *
 * The file formats posemeta writes and poseimport reads (one type, so a
 * launch line's `format=` means the same on both).
 */
typedef enum {
  GST_POSE_META_FORMAT_JSON = 0,     /*< nick=json >*/
  GST_POSE_META_FORMAT_OPENPOSE = 1, /*< nick=openpose >*/
} GstPoseMetaFormat;
#define GST_POSE_META_FORMAT_JSON_DESC "gst-pose JSON lines (one object per frame)"
#define GST_POSE_META_FORMAT_OPENPOSE_DESC "OpenPose --write_json (one file per frame)"

/**
 * GstPoseMetaMode:
 * @GST_POSE_META_MODE_EXPORT: write each frame's meta (file, directory, bus)
 * @GST_POSE_META_MODE_IMPORT: read keypoints and attach them to the frames
 *   (deprecated: the poseimport element)
 */
typedef enum {
  GST_POSE_META_MODE_EXPORT = 0, /*< nick=export >*/
  GST_POSE_META_MODE_IMPORT = 1, /*< nick=import >*/
} GstPoseMetaMode;
#define GST_POSE_META_MODE_EXPORT_DESC "Write each frame's pose metadata"
#define GST_POSE_META_MODE_IMPORT_DESC "Attach pose metadata read from location"

/**
 * GstPoseMetaKeypointScale:
 * @GST_POSE_META_KEYPOINT_SCALE_PIXELS: frame pixels
 * @GST_POSE_META_KEYPOINT_SCALE_ZERO_TO_ONE: 0..1
 * @GST_POSE_META_KEYPOINT_SCALE_PLUS_MINUS_ONE: -1..1
 *
 * posemeta's keypoint-scale: the values are the C API's GstPoseKeypointScale
 * (OpenPose's --keypoint_scale numbers).
 */
typedef enum {
  /* The C API's GstPoseKeypointScale numbers (gst_posemeta.cpp asserts it). */
  GST_POSE_META_KEYPOINT_SCALE_PIXELS = 0,         /*< nick=pixels >*/
  GST_POSE_META_KEYPOINT_SCALE_ZERO_TO_ONE = 3,    /*< nick=zero-to-one >*/
  GST_POSE_META_KEYPOINT_SCALE_PLUS_MINUS_ONE = 4, /*< nick=plus-minus-one >*/
} GstPoseMetaKeypointScale;
#define GST_POSE_META_KEYPOINT_SCALE_PIXELS_DESC "Frame pixels (OpenPose --keypoint_scale 0)"
#define GST_POSE_META_KEYPOINT_SCALE_ZERO_TO_ONE_DESC \
  "0..1, top-left to bottom-right pixel (OpenPose 3)"
#define GST_POSE_META_KEYPOINT_SCALE_PLUS_MINUS_ONE_DESC \
  "-1..1, top-left to bottom-right pixel (OpenPose 4)"

/**
 * GstPoseMetaQueueFull:
 * @GST_POSE_META_QUEUE_FULL_DROP_OLDEST: drop the oldest waiting message
 * @GST_POSE_META_QUEUE_FULL_BLOCK: wait for room (the pipeline waits for the broker)
 */
typedef enum {
  GST_POSE_META_QUEUE_FULL_DROP_OLDEST = 0, /*< nick=drop-oldest >*/
  GST_POSE_META_QUEUE_FULL_BLOCK = 1,       /*< nick=block >*/
} GstPoseMetaQueueFull;
#define GST_POSE_META_QUEUE_FULL_DROP_OLDEST_DESC "Drop the oldest waiting message"
#define GST_POSE_META_QUEUE_FULL_BLOCK_DESC "Wait for room (stalls the pipeline)"

/**
 * GstPoseMetaAuthFailure:
 * @GST_POSE_META_AUTH_FAILURE_ERROR: post an error (the pipeline stops)
 * @GST_POSE_META_AUTH_FAILURE_WARNING: post a warning and keep retrying
 */
typedef enum {
  GST_POSE_META_AUTH_FAILURE_ERROR = 0,   /*< nick=error >*/
  GST_POSE_META_AUTH_FAILURE_WARNING = 1, /*< nick=warning >*/
} GstPoseMetaAuthFailure;
#define GST_POSE_META_AUTH_FAILURE_ERROR_DESC "Post an error: the pipeline stops"
#define GST_POSE_META_AUTH_FAILURE_WARNING_DESC "Post a warning and keep retrying"

/**
 * GstPoseMetaUndelivered:
 * @GST_POSE_META_UNDELIVERED_ERROR: post an error (the run fails)
 * @GST_POSE_META_UNDELIVERED_WARNING: post a warning and let EOS go on
 *
 * What messages the broker has not acknowledged when flush-timeout ends at
 * EOS become.
 */
typedef enum {
  GST_POSE_META_UNDELIVERED_ERROR = 0,   /*< nick=error >*/
  GST_POSE_META_UNDELIVERED_WARNING = 1, /*< nick=warning >*/
} GstPoseMetaUndelivered;
#define GST_POSE_META_UNDELIVERED_ERROR_DESC "Post an error: the run fails"
#define GST_POSE_META_UNDELIVERED_WARNING_DESC "Post a warning and let EOS go on"
