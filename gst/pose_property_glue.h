/* gst-pose: the GObject property glue every element repeats: the flag sets,
 * the READY-only refusal, string and enum helpers, and marking enum types as
 * plugin API. Header-only; no element state.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#pragma once

#include <gst/gst.h>

#include <initializer_list>
#include <mutex>
#include <string>

namespace pose_property_glue {

// The flag sets of the elements' properties.
constexpr GParamFlags kReadWrite =
    static_cast<GParamFlags>(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS);
// Read in start(): set in NULL or READY (see refuse_while_running).
constexpr GParamFlags kReady = static_cast<GParamFlags>(kReadWrite | GST_PARAM_MUTABLE_READY);
// Read on every frame: may change while playing.
constexpr GParamFlags kPlaying = static_cast<GParamFlags>(kReadWrite | GST_PARAM_MUTABLE_PLAYING);
constexpr GParamFlags kReadOnly =
    static_cast<GParamFlags>(G_PARAM_READABLE | G_PARAM_STATIC_STRINGS);

// READY-only settings are read in start(); one changed while the element
// runs would read back a value the element does not use, so it is refused:
// true (and a warning on the bus saying what to do) when `pspec` is READY-only
// and `running`. Call from set_property before changing anything; `held`, the
// element's settings lock if set_property holds it, is released before the
// warning is posted (a bus sync handler may read properties).
inline bool refuse_while_running(GstElement *element, GParamSpec *pspec, bool running,
                                 std::unique_lock<std::mutex> *held = nullptr) {
  if (!(pspec->flags & GST_PARAM_MUTABLE_READY) || !running) return false;
  if (held) held->unlock();
  GST_ELEMENT_WARNING(element, LIBRARY, SETTINGS,
                      ("Property \"%s\" cannot change while the element is running", pspec->name),
                      ("%s is applied when the element starts; set it in the NULL or READY "
                       "state (the change is ignored)",
                       pspec->name));
  return true;
}

// A string property's value, NULL read as "".
inline std::string string_of(const GValue *value) {
  const gchar *v = g_value_get_string(value);
  return v ? v : "";
}

// The nick of an enum value (its number when the value is unknown), as the
// user writes it in a launch line.
inline std::string enum_nick(GType type, int value) {
  GEnumClass *klass = G_ENUM_CLASS(g_type_class_ref(type));
  GEnumValue *v = g_enum_get_value(klass, value);
  std::string nick = v ? v->value_nick : std::to_string(value);
  g_type_class_unref(klass);
  return nick;
}

// Enum types of properties, marked so that the documentation lists them.
inline void mark_plugin_api(std::initializer_list<GType> types) {
  for (GType t : types) gst_type_mark_as_plugin_api(t, static_cast<GstPluginAPIFlags>(0));
}

}  // namespace pose_property_glue
