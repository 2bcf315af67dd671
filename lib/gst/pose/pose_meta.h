/* GstPoseMeta: the people found on one video frame (multi-person 2D pose).
 *
 * One meta per buffer. It holds the skeleton layout (its name, keypoint names
 * and the limb pairs to draw), the frame size its coordinates refer to, and
 * the people: per person an id, a score, a bounding box and one keypoint per
 * layout entry (float x, y in frame pixels, a confidence, a visible flag),
 * a predicted flag and, optionally, the raw (unsmoothed)
 * keypoints, and the keypoints of the left and right hand and of the face
 * (#GstPoseKeypointSet). Ids are -1 until a tracker (`posetrack`) assigns them.
 *
 * Coordinates: frame pixels with pixel centres at integers (pixel i covers
 * [i - 0.5, i + 0.5)), as in lib/pose/geometry.h. The meta's scale transform
 * (videoscale and friends) multiplies coordinates by the size ratio. Both
 * conventions, and the scores, are in docs/METADATA.md ("Coordinates",
 * "Scores").
 *
 * C API, usable from C, C++ and Python (GObject introspection, namespace
 * GstPose).
 */
#pragma once

#include <gst/gst.h>
#include <gst/pose/pose_prelude.h>
#include <gst/pose/pose_types.h>

G_BEGIN_DECLS

/* ---- GstPoseKeypoint ---------------------------------------------------- */

/**
 * GstPoseKeypoint:
 * @x: horizontal position in frame pixels (pixel centres at integers)
 * @y: vertical position in frame pixels
 * @confidence: detector confidence (the heatmap value for poseparse), 0 if missing
 * @visible: %TRUE if the keypoint was found; when %FALSE the other fields are 0
 *
 * One keypoint of one person. A plain struct, also registered as a boxed type
 * so bindings can hold copies.
 */
typedef struct _GstPoseKeypoint {
  gfloat x;
  gfloat y;
  gfloat confidence;
  gboolean visible;
} GstPoseKeypoint;

#define GST_POSE_TYPE_KEYPOINT (gst_pose_keypoint_get_type())
GST_POSE_API
GType gst_pose_keypoint_get_type(void);

/**
 * gst_pose_keypoint_copy:
 * @keypoint: a #GstPoseKeypoint
 *
 * Returns: (transfer full): a newly allocated copy of @keypoint
 */
GST_POSE_API
GstPoseKeypoint *gst_pose_keypoint_copy(const GstPoseKeypoint *keypoint);

/**
 * gst_pose_keypoint_free:
 * @keypoint: (transfer full): a #GstPoseKeypoint from gst_pose_keypoint_copy()
 */
GST_POSE_API
void gst_pose_keypoint_free(GstPoseKeypoint *keypoint);

/* ---- GstPoseLayout ------------------------------------------------------ */

/**
 * GstPoseLayout:
 *
 * A skeleton layout: a name (such as "coco-18"), the keypoint names and the
 * pairs of keypoints joined by drawn limbs. Immutable and reference counted;
 * the built-in layouts come from the core model tables (pose::model_def).
 */
typedef struct _GstPoseLayout GstPoseLayout;

#define GST_POSE_TYPE_LAYOUT (gst_pose_layout_get_type())
GST_POSE_API
GType gst_pose_layout_get_type(void);

/**
 * gst_pose_layout_new_from_name:
 * @name: a built-in layout name: "coco-18", "body-25" or "mpi-15" (also
 *   "coco", "body25", "mpi")
 *
 * Returns: (transfer full) (nullable): the layout, or %NULL if @name is not a
 * built-in layout
 */
GST_POSE_API
GstPoseLayout *gst_pose_layout_new_from_name(const gchar *name);

/**
 * gst_pose_layout_new_from_model:
 * @model_type: a #GstPoseModelType
 *
 * Returns: (transfer full) (nullable): the layout of @model_type, %NULL if the
 * value is out of range
 */
GST_POSE_API
GstPoseLayout *gst_pose_layout_new_from_model(GstPoseModelType model_type);

/**
 * gst_pose_layout_new_custom:
 * @name: the layout name (not one of the built-in names)
 * @keypoint_names: (array length=n_keypoints): the keypoint names
 * @n_keypoints: number of keypoints (at least 1)
 * @pairs: (array length=n_pair_indices) (nullable): the limb pairs as a flat
 *   array of keypoint indices a0, b0, a1, b1, ...
 * @n_pair_indices: number of entries in @pairs (twice the number of pairs)
 *
 * Makes a layout for keypoints that are not one of the built-in models.
 *
 * Returns: (transfer full) (nullable): the layout, or %NULL if @name is empty,
 * @n_keypoints is 0, @n_pair_indices is odd or a pair index is out of range
 */
GST_POSE_API
GstPoseLayout *gst_pose_layout_new_custom(const gchar *name, const gchar *const *keypoint_names,
                                          guint n_keypoints, const guint *pairs,
                                          guint n_pair_indices);

/**
 * gst_pose_layout_ref:
 * @layout: a #GstPoseLayout
 *
 * Returns: (transfer full): @layout
 */
GST_POSE_API
GstPoseLayout *gst_pose_layout_ref(GstPoseLayout *layout);

/**
 * gst_pose_layout_unref:
 * @layout: (transfer full): a #GstPoseLayout
 */
GST_POSE_API
void gst_pose_layout_unref(GstPoseLayout *layout);

/**
 * gst_pose_layout_get_name:
 * @layout: a #GstPoseLayout
 *
 * Returns: (transfer none): the layout name, e.g. "coco-18"
 */
GST_POSE_API
const gchar *gst_pose_layout_get_name(const GstPoseLayout *layout);

/**
 * gst_pose_layout_get_model_type:
 * @layout: a #GstPoseLayout
 * @model_type: (out) (optional): the model of a built-in layout
 *
 * Returns: %TRUE if @layout is one of the built-in models
 */
GST_POSE_API
gboolean gst_pose_layout_get_model_type(const GstPoseLayout *layout, GstPoseModelType *model_type);

/**
 * gst_pose_layout_get_n_keypoints:
 * @layout: a #GstPoseLayout
 *
 * Returns: the number of keypoints of every person in this layout
 */
GST_POSE_API
guint gst_pose_layout_get_n_keypoints(const GstPoseLayout *layout);

/**
 * gst_pose_layout_get_keypoint_name:
 * @layout: a #GstPoseLayout
 * @index: keypoint index
 *
 * Returns: (transfer none) (nullable): the name of keypoint @index (e.g.
 * "Nose"), %NULL if out of range
 */
GST_POSE_API
const gchar *gst_pose_layout_get_keypoint_name(const GstPoseLayout *layout, guint index);

/**
 * gst_pose_layout_find_keypoint:
 * @layout: a #GstPoseLayout
 * @name: a keypoint name (case-sensitive)
 *
 * Returns: the index of the keypoint called @name, or -1
 */
GST_POSE_API
gint gst_pose_layout_find_keypoint(const GstPoseLayout *layout, const gchar *name);

/**
 * gst_pose_layout_get_n_pairs:
 * @layout: a #GstPoseLayout
 *
 * Returns: the number of limb pairs (for built-in models: the limbs
 * OpenPose draws, i.e. without the redundant ear-shoulder limbs)
 */
GST_POSE_API
guint gst_pose_layout_get_n_pairs(const GstPoseLayout *layout);

/**
 * gst_pose_layout_get_pair:
 * @layout: a #GstPoseLayout
 * @index: pair index
 * @keypoint_a: (out) (optional): the first keypoint of the pair
 * @keypoint_b: (out) (optional): the second keypoint of the pair
 *
 * Returns: %TRUE if @index is in range
 */
GST_POSE_API
gboolean gst_pose_layout_get_pair(const GstPoseLayout *layout, guint index, guint *keypoint_a,
                                  guint *keypoint_b);

/* ---- GstPoseMeta -------------------------------------------------------- */

#define GST_POSE_META_API_TYPE (gst_pose_meta_api_get_type())
#define GST_POSE_META_INFO (gst_pose_meta_get_info())

typedef struct _GstPoseMeta GstPoseMeta;

/**
 * GstPoseMeta:
 * @meta: parent #GstMeta
 *
 * The people of one frame. All access goes through the functions below; the
 * storage is private.
 */
struct _GstPoseMeta {
  GstMeta meta;

  /*< private >*/
  gpointer priv;
  gpointer _gst_reserved[GST_PADDING];
};

GST_POSE_API
GType gst_pose_meta_api_get_type(void);
GST_POSE_API
const GstMetaInfo *gst_pose_meta_get_info(void);

/**
 * gst_buffer_add_pose_meta:
 * @buffer: a writable #GstBuffer
 * @layout: (transfer none): the skeleton layout of the people
 * @width: width of the frame the coordinates refer to, in pixels
 * @height: height of the frame the coordinates refer to, in pixels
 *
 * Adds an empty pose meta (no people). A buffer should carry at most one; use
 * gst_buffer_get_pose_meta() first.
 *
 * Returns: (transfer none) (nullable): the new meta, %NULL on bad arguments
 */
GST_POSE_API
GstPoseMeta *gst_buffer_add_pose_meta(GstBuffer *buffer, GstPoseLayout *layout, guint width,
                                      guint height);

/**
 * gst_buffer_add_pose_meta_from_name:
 * @buffer: a writable #GstBuffer
 * @layout_name: a built-in layout name, see gst_pose_layout_new_from_name()
 * @width: frame width the coordinates refer to
 * @height: frame height the coordinates refer to
 *
 * Returns: (transfer none) (nullable): the new meta, %NULL if the layout name
 * is unknown
 */
GST_POSE_API
GstPoseMeta *gst_buffer_add_pose_meta_from_name(GstBuffer *buffer, const gchar *layout_name,
                                                guint width, guint height);

/**
 * gst_buffer_get_pose_meta:
 * @buffer: a #GstBuffer
 *
 * Returns: (transfer none) (nullable): the pose meta of @buffer, if any
 */
GST_POSE_API
GstPoseMeta *gst_buffer_get_pose_meta(GstBuffer *buffer);

/**
 * gst_pose_meta_get_layout:
 * @meta: a #GstPoseMeta
 *
 * Returns: (transfer none): the skeleton layout
 */
GST_POSE_API
GstPoseLayout *gst_pose_meta_get_layout(const GstPoseMeta *meta);

/**
 * gst_pose_meta_get_layout_name:
 * @meta: a #GstPoseMeta
 *
 * Returns: (transfer none): the layout name, e.g. "coco-18"
 */
GST_POSE_API
const gchar *gst_pose_meta_get_layout_name(const GstPoseMeta *meta);

/**
 * gst_pose_meta_get_n_keypoints:
 * @meta: a #GstPoseMeta
 *
 * Returns: keypoints per person (the layout's count)
 */
GST_POSE_API
guint gst_pose_meta_get_n_keypoints(const GstPoseMeta *meta);

/**
 * gst_pose_meta_get_keypoint_name:
 * @meta: a #GstPoseMeta
 * @index: keypoint index
 *
 * Returns: (transfer none) (nullable): the layout's name of keypoint @index
 */
GST_POSE_API
const gchar *gst_pose_meta_get_keypoint_name(const GstPoseMeta *meta, guint index);

/**
 * gst_pose_meta_get_n_pairs:
 * @meta: a #GstPoseMeta
 *
 * Returns: the layout's number of limb pairs
 */
GST_POSE_API
guint gst_pose_meta_get_n_pairs(const GstPoseMeta *meta);

/**
 * gst_pose_meta_get_pair:
 * @meta: a #GstPoseMeta
 * @index: pair index
 * @keypoint_a: (out) (optional): first keypoint index
 * @keypoint_b: (out) (optional): second keypoint index
 *
 * Returns: %TRUE if @index is in range
 */
GST_POSE_API
gboolean gst_pose_meta_get_pair(const GstPoseMeta *meta, guint index, guint *keypoint_a,
                                guint *keypoint_b);

/**
 * gst_pose_meta_get_width:
 * @meta: a #GstPoseMeta
 *
 * Returns: width of the frame the coordinates refer to
 */
GST_POSE_API
guint gst_pose_meta_get_width(const GstPoseMeta *meta);

/**
 * gst_pose_meta_get_height:
 * @meta: a #GstPoseMeta
 *
 * Returns: height of the frame the coordinates refer to
 */
GST_POSE_API
guint gst_pose_meta_get_height(const GstPoseMeta *meta);

/**
 * gst_pose_meta_set_frame_size:
 * @meta: a #GstPoseMeta
 * @width: new frame width
 * @height: new frame height
 *
 * Changes the frame size only; coordinates are left alone (see
 * gst_pose_meta_scale() to rescale them).
 */
GST_POSE_API
void gst_pose_meta_set_frame_size(GstPoseMeta *meta, guint width, guint height);

/**
 * gst_pose_meta_scale:
 * @meta: a #GstPoseMeta
 * @width: new frame width (> 0)
 * @height: new frame height (> 0)
 *
 * Rescales every keypoint and box to a frame of @width x @height: x is
 * multiplied by @width / old width, y likewise (the convention of the scale
 * transform, see docs/METADATA.md), then sets the frame size.
 */
GST_POSE_API
void gst_pose_meta_scale(GstPoseMeta *meta, guint width, guint height);

/**
 * gst_pose_meta_get_n_people:
 * @meta: a #GstPoseMeta
 *
 * Returns: the number of people
 */
GST_POSE_API
guint gst_pose_meta_get_n_people(const GstPoseMeta *meta);

/**
 * gst_pose_meta_add_person:
 * @meta: a #GstPoseMeta
 * @id: the person's id (-1 if not tracked)
 * @score: the person's score
 *
 * Appends a person whose keypoints are all missing and whose box is empty;
 * fill it with gst_pose_meta_set_keypoint() and
 * gst_pose_meta_set_person_bbox() (or gst_pose_meta_update_person_bbox()).
 *
 * Returns: the index of the new person
 */
GST_POSE_API
guint gst_pose_meta_add_person(GstPoseMeta *meta, gint id, gfloat score);

/**
 * gst_pose_meta_remove_person:
 * @meta: a #GstPoseMeta
 * @person: person index
 *
 * Removes a person; later people move down one index.
 *
 * Returns: %TRUE if @person was in range
 */
GST_POSE_API
gboolean gst_pose_meta_remove_person(GstPoseMeta *meta, guint person);

/**
 * gst_pose_meta_clear_people:
 * @meta: a #GstPoseMeta
 *
 * Removes all people.
 */
GST_POSE_API
void gst_pose_meta_clear_people(GstPoseMeta *meta);

/**
 * gst_pose_meta_get_person_id:
 * @meta: a #GstPoseMeta
 * @person: person index
 *
 * Returns: the id of @person, -1 if @person is out of range or not tracked
 */
GST_POSE_API
gint gst_pose_meta_get_person_id(const GstPoseMeta *meta, guint person);

/**
 * gst_pose_meta_set_person_id:
 * @meta: a #GstPoseMeta
 * @person: person index
 * @id: the new id
 *
 * Returns: %TRUE if @person was in range
 */
GST_POSE_API
gboolean gst_pose_meta_set_person_id(GstPoseMeta *meta, guint person, gint id);

/**
 * gst_pose_meta_get_person_predicted:
 * @meta: a #GstPoseMeta
 * @person: person index
 *
 * A predicted person was not detected on this frame: `posetrack` placed it
 * where its track's motion says it is (a frame the network skipped with
 * posepaf's inference-interval).
 *
 * Returns: %TRUE if @person is predicted; %FALSE if detected or out of range
 */
GST_POSE_API
gboolean gst_pose_meta_get_person_predicted(const GstPoseMeta *meta, guint person);

/**
 * gst_pose_meta_set_person_predicted:
 * @meta: a #GstPoseMeta
 * @person: person index
 * @predicted: %TRUE if the person comes from a prediction, not a detection
 *
 * Returns: %TRUE if @person was in range

 */
GST_POSE_API
gboolean gst_pose_meta_set_person_predicted(GstPoseMeta *meta, guint person, gboolean predicted);

/**
 * gst_pose_meta_get_raw_keypoints:
 * @meta: a #GstPoseMeta
 * @person: person index
 * @n_keypoints: (out): the number of keypoints returned (0 if none)
 *
 * The keypoints as detected, before smoothing (`posetrack` keeps them when
 * its keep-raw property is set); valid until the meta or its people change.
 *
 * Returns: (transfer none) (array length=n_keypoints) (nullable): the raw
 * keypoints in layout order, %NULL if @person is out of range or has none
 */
GST_POSE_API
const GstPoseKeypoint *gst_pose_meta_get_raw_keypoints(const GstPoseMeta *meta, guint person,
                                                       guint *n_keypoints);

/**
 * gst_pose_meta_set_raw_keypoints:
 * @meta: a #GstPoseMeta
 * @person: person index
 * @keypoints: (array length=n_keypoints) (nullable): keypoints in layout
 *   order, or %NULL to remove them
 * @n_keypoints: gst_pose_meta_get_n_keypoints(), or 0 with %NULL
 *
 * Returns: %TRUE if @person was in range and the count matched
 */
GST_POSE_API
gboolean gst_pose_meta_set_raw_keypoints(GstPoseMeta *meta, guint person,
                                         const GstPoseKeypoint *keypoints, guint n_keypoints);

/**
 * gst_pose_meta_get_person_score:
 * @meta: a #GstPoseMeta
 * @person: person index
 *
 * The person score (`score` in JSON). From `poseparse`: OpenPose's summed part
 * and limb scores (gst_pose_meta_get_person_score_sum()) divided by the number
 * of parts found, the value #GstPoseParse:min-score is compared with; 0 to
 * about 2, not a probability. Read from OpenPose JSON: the mean confidence of
 * the visible keypoints. See docs/METADATA.md, "Scores".
 *
 * Returns: the score of @person, 0 if out of range
 */
GST_POSE_API
gfloat gst_pose_meta_get_person_score(const GstPoseMeta *meta, guint person);

/**
 * gst_pose_meta_set_person_score:
 * @meta: a #GstPoseMeta
 * @person: person index
 * @score: the new score
 *
 * Returns: %TRUE if @person was in range
 */
GST_POSE_API
gboolean gst_pose_meta_set_person_score(GstPoseMeta *meta, guint person, gfloat score);

/**
 * gst_pose_meta_get_person_score_sum:
 * @meta: a #GstPoseMeta
 * @person: person index
 *
 * OpenPose's person score before any division: the sum of the person's part
 * (heatmap peak) scores and limb (PAF) scores, as `poseparse` computed it.
 * For a person whose producer did not set it (gst_pose_meta_add_person()
 * alone, JSON import) it is the score times the number of visible keypoints.
 *
 * Returns: the summed score of @person, 0 if out of range
 */
GST_POSE_API
gfloat gst_pose_meta_get_person_score_sum(const GstPoseMeta *meta, guint person);

/**
 * gst_pose_meta_set_person_score_sum:
 * @meta: a #GstPoseMeta
 * @person: person index
 * @score_sum: the summed part and limb scores
 *
 * Stores the summed score (what `poseparse` does for each person); the score
 * itself is not changed.
 *
 * Returns: %TRUE if @person was in range
 */
GST_POSE_API
gboolean gst_pose_meta_set_person_score_sum(GstPoseMeta *meta, guint person, gfloat score_sum);

/**
 * gst_pose_meta_get_person_openpose_score:
 * @meta: a #GstPoseMeta
 * @person: person index
 *
 * The score OpenPose reports for a person (its COCO results and `poseScores`):
 * gst_pose_meta_get_person_score_sum() divided by the model's number of parts
 * plus the limbs its association scores, a constant per model (18 + 19 = 37
 * for COCO-18, the redundant ear-shoulder limbs included); for a custom layout
 * the keypoints plus the pairs. Use it to rank people like OpenPose does;
 * `gst-pose-eval --person-score openpose` writes it.
 *
 * Returns: OpenPose's score of @person, 0 if out of range
 */
GST_POSE_API
gfloat gst_pose_meta_get_person_openpose_score(const GstPoseMeta *meta, guint person);

/**
 * gst_pose_meta_get_person_bbox:
 * @meta: a #GstPoseMeta
 * @person: person index
 * @x: (out) (optional): left edge in frame pixels
 * @y: (out) (optional): top edge in frame pixels
 * @width: (out) (optional): box width in pixels
 * @height: (out) (optional): box height in pixels
 *
 * Returns: %TRUE if @person was in range
 */
GST_POSE_API
gboolean gst_pose_meta_get_person_bbox(const GstPoseMeta *meta, guint person, gfloat *x, gfloat *y,
                                       gfloat *width, gfloat *height);

/**
 * gst_pose_meta_set_person_bbox:
 * @meta: a #GstPoseMeta
 * @person: person index
 * @x: left edge
 * @y: top edge
 * @width: box width
 * @height: box height
 *
 * Returns: %TRUE if @person was in range
 */
GST_POSE_API
gboolean gst_pose_meta_set_person_bbox(GstPoseMeta *meta, guint person, gfloat x, gfloat y,
                                       gfloat width, gfloat height);

/**
 * gst_pose_meta_update_person_bbox:
 * @meta: a #GstPoseMeta
 * @person: person index
 *
 * Sets the box of @person to the tight box of its visible keypoints (empty
 * box at 0 if none is visible).
 *
 * Returns: %TRUE if @person was in range
 */
GST_POSE_API
gboolean gst_pose_meta_update_person_bbox(GstPoseMeta *meta, guint person);

/**
 * gst_pose_meta_get_keypoint:
 * @meta: a #GstPoseMeta
 * @person: person index
 * @index: keypoint index in the layout
 * @keypoint: (out caller-allocates): the keypoint
 *
 * Returns: %TRUE if @person and @index were in range (else @keypoint is
 * zeroed)
 */
GST_POSE_API
gboolean gst_pose_meta_get_keypoint(const GstPoseMeta *meta, guint person, guint index,
                                    GstPoseKeypoint *keypoint);

/**
 * gst_pose_meta_set_keypoint:
 * @meta: a #GstPoseMeta
 * @person: person index
 * @index: keypoint index in the layout
 * @keypoint: the keypoint
 *
 * Returns: %TRUE if @person and @index were in range
 */
GST_POSE_API
gboolean gst_pose_meta_set_keypoint(GstPoseMeta *meta, guint person, guint index,
                                    const GstPoseKeypoint *keypoint);

/**
 * gst_pose_meta_get_keypoints:
 * @meta: a #GstPoseMeta
 * @person: person index
 * @n_keypoints: (out): the number of keypoints returned
 *
 * Direct read access to one person's keypoints, in layout order; valid until
 * the meta or its people change.
 *
 * Returns: (transfer none) (array length=n_keypoints) (nullable): the
 * keypoints, %NULL if @person is out of range
 */
GST_POSE_API
const GstPoseKeypoint *gst_pose_meta_get_keypoints(const GstPoseMeta *meta, guint person,
                                                   guint *n_keypoints);

/**
 * gst_pose_meta_set_keypoints:
 * @meta: a #GstPoseMeta
 * @person: person index
 * @keypoints: (array length=n_keypoints): keypoints in layout order
 * @n_keypoints: must equal gst_pose_meta_get_n_keypoints()
 *
 * Returns: %TRUE if @person was in range and the count matched
 */
GST_POSE_API
gboolean gst_pose_meta_set_keypoints(GstPoseMeta *meta, guint person,
                                     const GstPoseKeypoint *keypoints, guint n_keypoints);

/**
 * gst_pose_meta_get_n_visible_keypoints:
 * @meta: a #GstPoseMeta
 * @person: person index
 *
 * Returns: how many keypoints of @person are visible (0 if out of range)
 */
GST_POSE_API
guint gst_pose_meta_get_n_visible_keypoints(const GstPoseMeta *meta, guint person);

/* ---- Hand and face keypoint sets ----------------------------------------- */

/**
 * GstPoseKeypointSet:
 * @GST_POSE_KEYPOINT_SET_HAND_LEFT: the person's left hand, 21 keypoints
 *   (wrist, then 4 joints each of thumb, index, middle, ring and pinky: the
 *   layout of OpenPose's and MediaPipe's hand models)
 * @GST_POSE_KEYPOINT_SET_HAND_RIGHT: the person's right hand, 21 keypoints
 * @GST_POSE_KEYPOINT_SET_FACE: the face, 70 keypoints in OpenPose's layout
 *   (the 68 iBUG 300-W points, then the right and the left pupil)
 *
 * Keypoint sets a person can carry besides its body keypoints (`posehand`
 * and `poseface` add them). Left and right are the person's own (anatomical)
 * sides, as for the body's LWrist and RWrist.
 */
typedef enum {
  GST_POSE_KEYPOINT_SET_HAND_LEFT = 0,
  GST_POSE_KEYPOINT_SET_HAND_RIGHT = 1,
  GST_POSE_KEYPOINT_SET_FACE = 2,
} GstPoseKeypointSet;

GST_POSE_API
GType gst_pose_keypoint_set_get_type(void);
#define GST_POSE_TYPE_KEYPOINT_SET (gst_pose_keypoint_set_get_type())

/**
 * gst_pose_keypoint_set_get_n_keypoints:
 * @set: a #GstPoseKeypointSet
 *
 * Returns: the number of keypoints of @set: 21 for a hand, 70 for the face,
 * 0 for a value out of range
 */
GST_POSE_API
guint gst_pose_keypoint_set_get_n_keypoints(GstPoseKeypointSet set);

/**
 * gst_pose_meta_get_person_keypoint_set:
 * @meta: a #GstPoseMeta
 * @person: person index
 * @set: which set
 * @n_keypoints: (out): the number of keypoints returned (0 if none)
 *
 * A hand or the face of one person, in frame pixels like the body keypoints;
 * valid until the meta or its people change.
 *
 * Returns: (transfer none) (array length=n_keypoints) (nullable): the
 * keypoints of @set, %NULL if @person is out of range or has no such set
 */
GST_POSE_API
const GstPoseKeypoint *gst_pose_meta_get_person_keypoint_set(const GstPoseMeta *meta, guint person,
                                                             GstPoseKeypointSet set,
                                                             guint *n_keypoints);

/**
 * gst_pose_meta_set_person_keypoint_set:
 * @meta: a #GstPoseMeta
 * @person: person index
 * @set: which set
 * @keypoints: (array length=n_keypoints) (nullable): the keypoints, or %NULL
 *   to remove the set
 * @n_keypoints: gst_pose_keypoint_set_get_n_keypoints() of @set, or 0 with
 *   %NULL
 *
 * Returns: %TRUE if @person and @set were in range and the count matched
 */
GST_POSE_API
gboolean gst_pose_meta_set_person_keypoint_set(GstPoseMeta *meta, guint person,
                                               GstPoseKeypointSet set,
                                               const GstPoseKeypoint *keypoints, guint n_keypoints);

G_END_DECLS
