// The "pose" plugin: registers every gst-pose element.
#include <gst/gst.h>

#include "gst_pose_config.h"

GST_ELEMENT_REGISTER_DECLARE(posepaf);
GST_ELEMENT_REGISTER_DECLARE(poseparse);
GST_ELEMENT_REGISTER_DECLARE(poseoverlay);
GST_ELEMENT_REGISTER_DECLARE(posemeta);
GST_ELEMENT_REGISTER_DECLARE(posetrack);

static gboolean plugin_init(GstPlugin *plugin) {
  gboolean ok = TRUE;
  ok &= GST_ELEMENT_REGISTER(posepaf, plugin);
  ok &= GST_ELEMENT_REGISTER(poseparse, plugin);
  ok &= GST_ELEMENT_REGISTER(poseoverlay, plugin);
  ok &= GST_ELEMENT_REGISTER(posemeta, plugin);
  ok &= GST_ELEMENT_REGISTER(posetrack, plugin);
  return ok;
}

#define PACKAGE GST_POSE_PACKAGE
GST_PLUGIN_DEFINE(GST_VERSION_MAJOR, GST_VERSION_MINOR, pose,
                  "Multi-person 2D pose estimation with Part Affinity Fields", plugin_init,
                  GST_POSE_VERSION, "LGPL", GST_POSE_PACKAGE, GST_POSE_ORIGIN)
