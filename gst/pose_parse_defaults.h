/* The parser thresholds of the network posepaf runs (a model preset's
 * pose::PresetParseThresholds), sent downstream by posepaf as a sticky custom
 * event so that poseparse uses them where its own properties are unset
 * (-1). One definition of the event for both elements.
 *
 * The event's structure is named "GstPoseParseDefaults"; it has "model-type"
 * (int, GstPoseModelType) and, for each threshold the network sets,
 * "peak-threshold", "paf-threshold", "min-above-fraction", "min-score"
 * (float) and "min-parts", "refine-radius" (int). posepaf sends one on every
 * start, with no thresholds when its network has none, so a model change
 * also resets them.
 */
#pragma once

#include <gst/gst.h>

#include "pose/net/model_presets.h"

#define GST_POSE_PARSE_DEFAULTS_EVENT_NAME "GstPoseParseDefaults"

static inline GstEvent *gst_pose_parse_defaults_event_new(const pose::PresetParseThresholds &t,
                                                          int model_type) {
  GstStructure *s = gst_structure_new(GST_POSE_PARSE_DEFAULTS_EVENT_NAME, "model-type", G_TYPE_INT,
                                      model_type, nullptr);
  if (t.peak_threshold >= 0)
    gst_structure_set(s, "peak-threshold", G_TYPE_FLOAT, t.peak_threshold, nullptr);
  if (t.paf_threshold >= 0)
    gst_structure_set(s, "paf-threshold", G_TYPE_FLOAT, t.paf_threshold, nullptr);
  if (t.min_above_fraction >= 0)
    gst_structure_set(s, "min-above-fraction", G_TYPE_FLOAT, t.min_above_fraction, nullptr);
  if (t.min_parts >= 0) gst_structure_set(s, "min-parts", G_TYPE_INT, t.min_parts, nullptr);
  if (t.min_score >= 0) gst_structure_set(s, "min-score", G_TYPE_FLOAT, t.min_score, nullptr);
  if (t.refine_radius >= 0)
    gst_structure_set(s, "refine-radius", G_TYPE_INT, t.refine_radius, nullptr);
  return gst_event_new_custom(GST_EVENT_CUSTOM_DOWNSTREAM_STICKY, s);
}

// True when `event` is one; fills *t (unset fields -1) and *model_type.
static inline bool gst_pose_parse_defaults_event_parse(GstEvent *event,
                                                       pose::PresetParseThresholds *t,
                                                       int *model_type) {
  if (GST_EVENT_TYPE(event) != GST_EVENT_CUSTOM_DOWNSTREAM_STICKY) return false;
  const GstStructure *s = gst_event_get_structure(event);
  if (!s || !gst_structure_has_name(s, GST_POSE_PARSE_DEFAULTS_EVENT_NAME)) return false;
  *t = pose::PresetParseThresholds();
  if (!gst_structure_get_int(s, "model-type", model_type)) *model_type = -1;
  gint i;
  auto get_float = [&](const char *name, float *out) {
    const GValue *v = gst_structure_get_value(s, name);
    if (v && G_VALUE_HOLDS_FLOAT(v)) *out = g_value_get_float(v);
  };
  get_float("peak-threshold", &t->peak_threshold);
  get_float("paf-threshold", &t->paf_threshold);
  get_float("min-above-fraction", &t->min_above_fraction);
  get_float("min-score", &t->min_score);
  if (gst_structure_get_int(s, "min-parts", &i)) t->min_parts = i;
  if (gst_structure_get_int(s, "refine-radius", &i)) t->refine_radius = i;
  return true;
}
