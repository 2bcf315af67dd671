/* The JSON forms of GstPoseMeta (json-glib), shared by every element and
 * tool: gst-pose's own one-object-per-frame form (written one per line, "JSON
 * lines") and OpenPose's --write_json form. docs/METADATA.md has both schemas.
 */
#pragma once

#include <gst/gst.h>
#include <gst/pose/pose_prelude.h>
#include <gst/pose/pose_meta.h>

G_BEGIN_DECLS

/**
 * GST_POSE_JSON_ERROR:
 *
 * Error domain of the JSON readers.
 */
#define GST_POSE_JSON_ERROR (gst_pose_json_error_quark())
GST_POSE_API
GQuark gst_pose_json_error_quark(void);

/**
 * GstPoseJsonError:
 * @GST_POSE_JSON_ERROR_SYNTAX: the text is not valid JSON
 * @GST_POSE_JSON_ERROR_SCHEMA: valid JSON that does not follow the schema
 *   (missing member, wrong type, wrong keypoint count, ...)
 * @GST_POSE_JSON_ERROR_LAYOUT: unknown layout name, or a keypoint count that
 *   fits no layout
 *
 * Errors of the JSON readers. Messages name the offending member and, for
 * JSON lines, start with "line N: ".
 */
typedef enum {
  GST_POSE_JSON_ERROR_SYNTAX,
  GST_POSE_JSON_ERROR_SCHEMA,
  GST_POSE_JSON_ERROR_LAYOUT,
} GstPoseJsonError;

/**
 * gst_pose_meta_to_json:
 * @meta: (nullable): the people of the frame; %NULL writes an empty people
 *   list with @layout_name, @width and @height
 * @frame: frame index (counted from 0 at the start of the stream)
 * @pts: the buffer's presentation time in ns, or %GST_CLOCK_TIME_NONE
 *   (written as null)
 * @layout_name: (nullable): layout used when @meta is %NULL ("coco-18" if
 *   %NULL)
 * @width: frame width used when @meta is %NULL
 * @height: frame height used when @meta is %NULL
 *
 * Writes one frame as a single-line JSON object:
 * {"frame": n, "pts": ns|null, "width": W, "height": H, "layout": "coco-18",
 *  "people": [{"id": i, "score": s, "bbox": [x, y, w, h],
 *  "keypoints": [[x, y, c], ...]}]}
 * with one [x, y, c] per layout keypoint and [0, 0, 0] for a missing one. A
 * custom layout also writes "keypoint_names" and "pairs". A predicted person
 * (gst_pose_meta_get_person_predicted()) also has "predicted": true, and one
 * with raw keypoints "raw_keypoints" in the form of "keypoints". A person with
 * hands or a face (#GstPoseKeypointSet) also has "hand_left", "hand_right"
 * (21 [x, y, c] each) and "face" (70), each only where present.
 *
 * Returns: (transfer full): the JSON text, without a trailing newline
 */
GST_POSE_API
gchar *gst_pose_meta_to_json(const GstPoseMeta *meta, guint64 frame, GstClockTime pts,
                             const gchar *layout_name, guint width, guint height);

/**
 * GST_POSE_JSON_SCHEMA:
 *
 * The name of the message schema gst_pose_meta_to_json_message() writes:
 * "gst-pose/1". Its members only ever gain optional additions; a change that
 * could break a reader gets a new name (docs/METADATA.md, docs/gst-pose-1.schema.json).
 */
#define GST_POSE_JSON_SCHEMA "gst-pose/1"

/**
 * gst_pose_meta_to_json_message:
 * @meta: (nullable): as for gst_pose_meta_to_json()
 * @frame: frame index
 * @pts: the buffer's presentation time in ns, or %GST_CLOCK_TIME_NONE
 * @layout_name: (nullable): layout used when @meta is %NULL
 * @width: frame width used when @meta is %NULL
 * @height: frame height used when @meta is %NULL
 * @source: (nullable): the stream's name (a camera, a pipeline)
 * @wall_time_us: wall-clock time of the frame in microseconds since the Unix
 *   epoch (g_get_real_time())
 *
 * Writes the frame as a gst-pose/1 message, what `posemeta` writes to files
 * and MQTT: gst_pose_meta_to_json()'s object preceded by
 * "schema": "gst-pose/1", "source" and "timestamp" (ISO 8601 UTC with
 * milliseconds, e.g. "2026-12-15T08:49:36.123Z").
 *
 * Returns: (transfer full): the JSON text, without a trailing newline
 */
GST_POSE_API
gchar *gst_pose_meta_to_json_message(const GstPoseMeta *meta, guint64 frame, GstClockTime pts,
                                     const gchar *layout_name, guint width, guint height,
                                     const gchar *source, gint64 wall_time_us);

/**
 * gst_buffer_add_pose_meta_from_json:
 * @buffer: a writable #GstBuffer
 * @json: one frame in the form gst_pose_meta_to_json() or
 *   gst_pose_meta_to_json_message() writes ("schema", when present, must be
 *   "gst-pose/1"; "source" and "timestamp" are not read)
 * @line: the line number of @json in a JSON-lines file (1-based), used in
 *   error messages; 0 if not from a file
 * @frame: (out) (optional): the "frame" member
 * @pts: (out) (optional): the "pts" member, %GST_CLOCK_TIME_NONE for null or -1
 * @error: return location for a #GError
 *
 * Parses one frame and adds its people to @buffer as a new #GstPoseMeta.
 *
 * Returns: (transfer none) (nullable): the new meta, or %NULL with @error set
 */
GST_POSE_API
GstPoseMeta *gst_buffer_add_pose_meta_from_json(GstBuffer *buffer, const gchar *json, guint line,
                                                guint64 *frame, GstClockTime *pts, GError **error);

/**
 * gst_pose_meta_to_openpose_json:
 * @meta: (nullable): the people of the frame; %NULL gives an empty people list
 *
 * Writes OpenPose's --write_json form: {"version":1.3,"people":[{"person_id":
 * [id],"pose_keypoints_2d":[x,y,c,...],"face_keypoints_2d":[], ...}]} with the
 * the 3-D arrays empty and 0,0,0 for missing keypoints. "face_keypoints_2d",
 * "hand_left_keypoints_2d" and "hand_right_keypoints_2d" hold the person's
 * #GstPoseKeypointSet (70 * 3 and 21 * 3 values); when some person of the
 * frame has a set and another has not, the other's array is all zeros at full
 * length, as OpenPose writes a part it did not find; with no person having
 * it, the array is empty (OpenPose with that module off).
 *
 * Returns: (transfer full): the JSON text
 */
GST_POSE_API
gchar *gst_pose_meta_to_openpose_json(const GstPoseMeta *meta);

/**
 * GstPoseKeypointScale:
 * @GST_POSE_KEYPOINT_SCALE_PIXELS: frame pixels (OpenPose --keypoint_scale 0)
 * @GST_POSE_KEYPOINT_SCALE_ZERO_TO_ONE: x / (width - 1), y / (height - 1): the
 *   top-left pixel centre is (0, 0), the bottom-right one (1, 1) (OpenPose 3)
 * @GST_POSE_KEYPOINT_SCALE_PLUS_MINUS_ONE: the same mapped to [-1, 1] (OpenPose 4)
 *
 * Coordinates of an OpenPose export, as OpenPose's --keypoint_scale. Missing
 * keypoints stay 0, 0, 0 in every scale.
 */
typedef enum {
  GST_POSE_KEYPOINT_SCALE_PIXELS = 0,
  GST_POSE_KEYPOINT_SCALE_ZERO_TO_ONE = 3,
  GST_POSE_KEYPOINT_SCALE_PLUS_MINUS_ONE = 4,
} GstPoseKeypointScale;

/**
 * gst_pose_meta_to_openpose_json_full:
 * @meta: (nullable): the people of the frame; %NULL gives an empty people list
 * @scale: the coordinate scale
 * @width: frame width for @scale when @meta is %NULL (else the meta's)
 * @height: see @width
 * @candidates: (nullable) (array): part candidates x, y, score, part after part
 * @counts: (nullable) (array length=n_parts): the number of candidates of each part
 * @n_parts: parts in @counts; 0 writes no "part_candidates"
 *
 * gst_pose_meta_to_openpose_json() with a coordinate scale and, when @n_parts
 * > 0, OpenPose's --part_candidates member: "part_candidates":[{"0":[x, y,
 * score, ...], "1": [...], ...}] with every heatmap peak of each part (before
 * the association into people), in the same scale.
 *
 * Returns: (transfer full): the JSON text
 */
GST_POSE_API
gchar *gst_pose_meta_to_openpose_json_full(const GstPoseMeta *meta, GstPoseKeypointScale scale,
                                           guint width, guint height, const gfloat *candidates,
                                           const guint *counts, guint n_parts);

/**
 * gst_buffer_add_pose_meta_from_openpose_json:
 * @buffer: a writable #GstBuffer
 * @json: an OpenPose --write_json document
 * @layout_name: (nullable): the layout of "pose_keypoints_2d"; %NULL infers it
 *   from the keypoint count (18: coco-18, 25: body-25, 15: mpi-15)
 * @width: the frame size the coordinates refer to (OpenPose does not store it)
 * @height: see @width
 * @error: return location for a #GError
 *
 * Parses an OpenPose file. A keypoint is visible when its confidence is > 0;
 * "face_keypoints_2d" and the hand arrays, when they hold any visible point,
 * become the person's #GstPoseKeypointSet (they must be empty or 70 * 3 and
 * 21 * 3 values long);
 * the person score is the mean confidence of the visible keypoints and the box
 * their tight box (OpenPose stores neither); "person_id" [-1] or absent gives
 * id -1.
 *
 * Returns: (transfer none) (nullable): the new meta, or %NULL with @error set
 */
GST_POSE_API
GstPoseMeta *gst_buffer_add_pose_meta_from_openpose_json(GstBuffer *buffer, const gchar *json,
                                                         const gchar *layout_name, guint width,
                                                         guint height, GError **error);

/**
 * gst_pose_openpose_json_filename:
 * @frame: frame index
 *
 * Returns: (transfer full): OpenPose's file name for a frame of a stream,
 * "<12-digit frame>_keypoints.json", e.g. "000000000042_keypoints.json"
 */
GST_POSE_API
gchar *gst_pose_openpose_json_filename(guint64 frame);

/**
 * gst_pose_openpose_json_filename_for_input:
 * @input: (nullable): the input's file name or path ("dir/clip.mp4"), %NULL
 *   for a stream (camera, network)
 * @is_image: %TRUE when @input is a still image
 * @frame: frame index
 *
 * OpenPose's names: "<image name>_keypoints.json" for an image
 * ("COCO_val2014_000000000192.jpg" gives "COCO_val2014_000000000192_keypoints.json"),
 * "<video name>_<12-digit frame>_keypoints.json" for a video file, and
 * gst_pose_openpose_json_filename() for a stream. The name is the file name
 * without directory and extension.
 *
 * Returns: (transfer full): the file name
 */
GST_POSE_API
gchar *gst_pose_openpose_json_filename_for_input(const gchar *input, gboolean is_image,
                                                 guint64 frame);

G_END_DECLS
