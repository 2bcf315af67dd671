// The "pose" plugin: registers every gst-pose element.
#include <gst/gst.h>

#include "gst_pose_config.h"

#ifdef GST_POSE_HAVE_POSEPAF
GST_ELEMENT_REGISTER_DECLARE(posepaf);
#endif
#ifdef GST_POSE_HAVE_POSEPARSE
GST_ELEMENT_REGISTER_DECLARE(poseparse);
#endif
#ifdef GST_POSE_HAVE_POSEOVERLAY
GST_ELEMENT_REGISTER_DECLARE(poseoverlay);
#endif
#ifdef GST_POSE_HAVE_POSEMETA
GST_ELEMENT_REGISTER_DECLARE(posemeta);
#endif

static gboolean plugin_init(GstPlugin *plugin) {
  gboolean ok = TRUE;
#ifdef GST_POSE_HAVE_POSEPAF
  ok &= GST_ELEMENT_REGISTER(posepaf, plugin);
#endif
#ifdef GST_POSE_HAVE_POSEPARSE
  ok &= GST_ELEMENT_REGISTER(poseparse, plugin);
#endif
#ifdef GST_POSE_HAVE_POSEOVERLAY
  ok &= GST_ELEMENT_REGISTER(poseoverlay, plugin);
#endif
#ifdef GST_POSE_HAVE_POSEMETA
  ok &= GST_ELEMENT_REGISTER(posemeta, plugin);
#endif
  (void)plugin;
  return ok;
}

#define PACKAGE GST_POSE_PACKAGE
GST_PLUGIN_DEFINE(GST_VERSION_MAJOR, GST_VERSION_MINOR, pose,
                  "Multi-person 2D pose estimation with Part Affinity Fields", plugin_init,
                  GST_POSE_VERSION, "LGPL", GST_POSE_PACKAGE, GST_POSE_ORIGIN)
