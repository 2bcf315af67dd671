// rtsp_serve_pose: serves a video annotated with pose skeletons over RTSP.
//
//   rtsp_serve_pose [VIDEO] [PORT]      (defaults: the shared video, 8554)
//   then: gst-launch-1.0 rtspsrc location=rtsp://127.0.0.1:8554/pose ! decodebin ! autovideosink
//   or:   ffplay / vlc rtsp://127.0.0.1:8554/pose
//
// Each client gets its own pipeline (the factory is not shared): the file is
// decoded, run through posepaf ! poseparse ! poseoverlay, re-encoded with
// x264enc and packetised by rtph264pay (pay0). A session plays the file once.
#include <gst/gst.h>
#include <gst/rtsp-server/rtsp-server.h>

#include <cstdio>
#include <string>

int main(int argc, char **argv) {
  gst_init(&argc, &argv);
#ifdef POSE_PLUGIN_DIR
  gst_registry_scan_path(gst_registry_get(), POSE_PLUGIN_DIR);
#endif
  std::string video = argc > 1 ? argv[1] : "";
#ifdef POSE_DEFAULT_VIDEO
  if (video.empty()) video = POSE_DEFAULT_VIDEO;
#endif
  const std::string port = argc > 2 ? argv[2] : "8554";
  if (video.empty()) {
    std::fprintf(stderr, "usage: %s VIDEO [PORT]\n", argv[0]);
    return 2;
  }
  if (!g_file_test(video.c_str(), G_FILE_TEST_EXISTS)) {
    std::fprintf(stderr, "video '%s' not found\n", video.c_str());
    return 1;
  }
  if (!gst_element_factory_find("posepaf")) {
    std::fprintf(stderr, "the pose plugin is not found: set GST_PLUGIN_PATH to build/gst\n");
    return 1;
  }

  GMainLoop *loop = g_main_loop_new(nullptr, FALSE);
  GstRTSPServer *server = gst_rtsp_server_new();
  gst_rtsp_server_set_address(server, "127.0.0.1");
  gst_rtsp_server_set_service(server, port.c_str());

  gchar *location = g_strescape(video.c_str(), nullptr);
  const std::string launch =
      std::string("( filesrc location=\"") + location +
      "\" ! decodebin ! videoconvert ! posepaf ! poseparse ! poseoverlay ! videoconvert ! "
      "x264enc tune=zerolatency speed-preset=veryfast ! rtph264pay name=pay0 pt=96 )";
  g_free(location);
  GstRTSPMediaFactory *factory = gst_rtsp_media_factory_new();
  gst_rtsp_media_factory_set_launch(factory, launch.c_str());
  GstRTSPMountPoints *mounts = gst_rtsp_server_get_mount_points(server);
  gst_rtsp_mount_points_add_factory(mounts, "/pose", factory);
  g_object_unref(mounts);

  if (gst_rtsp_server_attach(server, nullptr) == 0) {
    std::fprintf(stderr, "could not listen on 127.0.0.1:%s (port in use?)\n", port.c_str());
    return 1;
  }
  std::printf("serving %s annotated at rtsp://127.0.0.1:%s/pose\n", video.c_str(), port.c_str());
  g_main_loop_run(loop);
  g_object_unref(server);
  g_main_loop_unref(loop);
  return 0;
}
