// The "pose" plugin: registers every gst-pose element.
#include <gst/gst.h>

#include "gst_pose_config.h"
#include "pose/net/model_presets.h"

GST_ELEMENT_REGISTER_DECLARE(posepaf);
GST_ELEMENT_REGISTER_DECLARE(poseparse);
GST_ELEMENT_REGISTER_DECLARE(poseoverlay);
GST_ELEMENT_REGISTER_DECLARE(posemeta);
GST_ELEMENT_REGISTER_DECLARE(poseimport);
GST_ELEMENT_REGISTER_DECLARE(posetrack);
GST_ELEMENT_REGISTER_DECLARE(posehand);
GST_ELEMENT_REGISTER_DECLARE(poseface);

// An installed plugin (in <prefix>/GST_POSE_PLUGIN_SUBDIR) finds the models
// folder of its own prefix, wherever that prefix is now.
static void find_installed_models(GstPlugin *plugin) {
  const gchar *file = gst_plugin_get_filename(plugin);
  if (!file || !*GST_POSE_PLUGIN_TO_MODELS) return;
  gchar *dir = g_path_get_dirname(file);
  if (g_str_has_suffix(dir, "/" GST_POSE_PLUGIN_SUBDIR)) {
    gchar *models = g_build_filename(dir, GST_POSE_PLUGIN_TO_MODELS, nullptr);
    gchar *canonical = g_canonicalize_filename(models, nullptr);
    pose::set_installed_model_dir(canonical);
    g_free(canonical);
    g_free(models);
  }
  g_free(dir);
}

static gboolean plugin_init(GstPlugin *plugin) {
  find_installed_models(plugin);
  gboolean ok = TRUE;
  ok &= GST_ELEMENT_REGISTER(posepaf, plugin);
  ok &= GST_ELEMENT_REGISTER(poseparse, plugin);
  ok &= GST_ELEMENT_REGISTER(poseoverlay, plugin);
  ok &= GST_ELEMENT_REGISTER(posemeta, plugin);
  ok &= GST_ELEMENT_REGISTER(poseimport, plugin);
  ok &= GST_ELEMENT_REGISTER(posetrack, plugin);
  ok &= GST_ELEMENT_REGISTER(posehand, plugin);
  ok &= GST_ELEMENT_REGISTER(poseface, plugin);
  return ok;
}

#define PACKAGE GST_POSE_PACKAGE
GST_PLUGIN_DEFINE(GST_VERSION_MAJOR, GST_VERSION_MINOR, pose,
                  "Multi-person 2D pose estimation with Part Affinity Fields", plugin_init,
                  GST_POSE_VERSION, "LGPL", GST_POSE_PACKAGE, GST_POSE_ORIGIN)
