// The first frame of a real pipeline: the element tests that run the model on
// an image ("filesrc ! jpegdec ! videoconvert ! posepaf ! poseparse ! appsink
// name=sink") and look at the GstPoseMeta it produces. One definition of the
// launch, pull and tear-down.
#pragma once

#include <gst/app/gstappsink.h>
#include <gst/gst.h>

#include <string>

// "filesrc location=<image> ! jpegdec ! videoconvert ! posepaf ! poseparse<parse_props> ! appsink
// name=sink"
inline std::string pose_test_image_launch(const std::string &image,
                                          const std::string &parse_props = "") {
  return "filesrc location=\"" + image + "\" ! jpegdec ! videoconvert ! posepaf ! poseparse" +
         (parse_props.empty() ? "" : " " + parse_props) + " ! appsink name=sink";
}

// Runs `launch` (ending in "appsink name=sink") until its first sample and
// stops it. The sample (unref it), or nullptr with *error set: the launch line
// does not parse, the pipeline does not start or no frame came within timeout.
inline GstSample *pose_test_first_sample(const std::string &launch, GstClockTime timeout,
                                         std::string *error) {
  GError *err = nullptr;
  GstElement *pipe = gst_parse_launch(launch.c_str(), &err);
  if (!pipe || err) {
    *error = launch + ": " + (err ? err->message : "does not parse");
    g_clear_error(&err);
    if (pipe) gst_object_unref(pipe);
    return nullptr;
  }
  GstElement *sink = gst_bin_get_by_name(GST_BIN(pipe), "sink");
  GstSample *sample = nullptr;
  if (!sink)
    *error = launch + ": no element named sink";
  else if (gst_element_set_state(pipe, GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE)
    *error = launch + ": does not start";
  else if (!(sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), timeout)))
    *error = "no frame out of " + launch;
  gst_element_set_state(pipe, GST_STATE_NULL);
  if (sink) gst_object_unref(sink);
  gst_object_unref(pipe);
  return sample;
}
