// Property specs against the core: the default of a numeric property, and
// each end of its range set in turn, so a test can check that every value a
// property accepts is one the core library accepts (no value may turn into a
// per-frame stream error) and that the defaults are the core's own.
#pragma once

#include <gst/gst.h>

#include <functional>
#include <initializer_list>
#include <limits>
#include <string>

// The GParamSpec of `name`, or nullptr.
inline GParamSpec *pose_test_property_spec(GstElement *element, const char *name) {
  return g_object_class_find_property(G_OBJECT_GET_CLASS(element), name);
}

// Default, minimum and maximum of an int, uint, float, double or boolean
// property as doubles (booleans: 0 .. 1); false for other types.
inline bool pose_test_property_numbers(GParamSpec *spec, double *def, double *min, double *max) {
  if (G_IS_PARAM_SPEC_INT(spec)) {
    const GParamSpecInt *s = G_PARAM_SPEC_INT(spec);
    *def = s->default_value, *min = s->minimum, *max = s->maximum;
  } else if (G_IS_PARAM_SPEC_UINT(spec)) {
    const GParamSpecUInt *s = G_PARAM_SPEC_UINT(spec);
    *def = s->default_value, *min = s->minimum, *max = s->maximum;
  } else if (G_IS_PARAM_SPEC_FLOAT(spec)) {
    const GParamSpecFloat *s = G_PARAM_SPEC_FLOAT(spec);
    *def = s->default_value, *min = s->minimum, *max = s->maximum;
  } else if (G_IS_PARAM_SPEC_DOUBLE(spec)) {
    const GParamSpecDouble *s = G_PARAM_SPEC_DOUBLE(spec);
    *def = s->default_value, *min = s->minimum, *max = s->maximum;
  } else if (G_IS_PARAM_SPEC_BOOLEAN(spec)) {
    *def = G_PARAM_SPEC_BOOLEAN(spec)->default_value, *min = 0, *max = 1;
  } else {
    return false;
  }
  return true;
}

// The default of a numeric property of `factory` (NaN when it has none).
inline double pose_test_property_default(const char *factory, const char *name) {
  GstElement *e = gst_element_factory_make(factory, nullptr);
  if (!e) return std::numeric_limits<double>::quiet_NaN();
  double def = std::numeric_limits<double>::quiet_NaN(), min, max;
  if (GParamSpec *spec = pose_test_property_spec(e, name))
    if (!pose_test_property_numbers(spec, &def, &min, &max))
      def = std::numeric_limits<double>::quiet_NaN();
  gst_object_unref(e);
  return def;
}

// For each property and each end of its range (minimum, then maximum): a
// launch-line setting "name=value" (exact: floats as %.17g, the double of
// the float, which reads back as the same float) for `run`, which returns false (after its
// own message) when the element did not work with it.
inline bool pose_test_each_range_end(const char *factory, std::initializer_list<const char *> names,
                                     const std::function<bool(const std::string &)> &run) {
  GstElement *e = gst_element_factory_make(factory, nullptr);
  if (!e) return false;
  bool ok = true;
  for (const char *name : names) {
    double def, min, max;
    GParamSpec *spec = pose_test_property_spec(e, name);
    if (!spec || !pose_test_property_numbers(spec, &def, &min, &max)) {
      g_printerr("%s has no numeric property %s\n", factory, name);
      ok = false;
      continue;
    }
    const bool integral = !G_IS_PARAM_SPEC_FLOAT(spec) && !G_IS_PARAM_SPEC_DOUBLE(spec);
    for (double end : {min, max}) {
      gchar *text =
          integral ? g_strdup_printf("%s=%.0f", name, end) : g_strdup_printf("%s=%.17g", name, end);
      if (!run(text)) ok = false;
      g_free(text);
    }
  }
  gst_object_unref(e);
  return ok;
}
