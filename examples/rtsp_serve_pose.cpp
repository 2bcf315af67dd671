// rtsp_serve_pose: serves a video annotated with pose skeletons over RTSP, as
// a live camera would: every frame it processes is sent at once, re-timestamped
// with the time it entered the pipeline.
//
//   build/examples/rtsp_serve_pose [--address ADDR] [--port PORT] [--loop] [VIDEO] [PORT]
//     (defaults: 127.0.0.1, 8554, play once, the shared video; the port may be
//     given either way)
//   then: gst-launch-1.0 rtspsrc location=rtsp://127.0.0.1:8554/pose latency=200 ! decodebin ! autovideosink
//   or:   ffplay / vlc rtsp://127.0.0.1:8554/pose
//
// Each client gets its own media (the factory is not shared). A "player"
// pipeline decodes the file in real time (its appsink syncs to the clock) and
// hands each frame, timestamps cleared, to the media's live appsrc
// (do-timestamp: the frame's time is when it arrives). The appsrc keeps at most
// one frame waiting and drops the older one when the network is busy, so the
// stream stays live; posepaf ! poseparse ! poseoverlay run on what is taken,
// x264enc (zerolatency) and rtph264pay (pay0) send it. --loop seeks the player
// back to the start at the end of the file; without it the stream ends there.
// --address 0.0.0.0 serves every interface.
#include <gst/app/gstappsink.h>
#include <gst/app/gstappsrc.h>
#include <gst/gst.h>
#include <gst/rtsp-server/rtsp-server.h>

#include <cstdio>
#include <string>

namespace {

struct Options {
  std::string video;
  bool loop = false;
};

// One client's file reader, feeding its media's appsrc.
struct Player {
  GstElement *pipeline = nullptr;
  GstElement *appsrc = nullptr;  // the media's, referenced
  bool loop = false;
  guint bus_watch = 0;
};

GstFlowReturn on_frame(GstAppSink *sink, gpointer data) {
  auto *player = static_cast<Player *>(data);
  GstSample *sample = gst_app_sink_pull_sample(sink);
  if (!sample) return GST_FLOW_EOS;
  // The file's timestamps are replaced by the live appsrc's (do-timestamp).
  GstBuffer *buf = gst_buffer_copy(gst_sample_get_buffer(sample));
  GST_BUFFER_PTS(buf) = GST_BUFFER_DTS(buf) = GST_BUFFER_DURATION(buf) = GST_CLOCK_TIME_NONE;
  GstCaps *caps = gst_sample_get_caps(sample);
  GstCaps *current = gst_app_src_get_caps(GST_APP_SRC(player->appsrc));
  if (caps && (!current || !gst_caps_is_equal(caps, current)))
    gst_app_src_set_caps(GST_APP_SRC(player->appsrc), caps);
  if (current) gst_caps_unref(current);
  gst_sample_unref(sample);
  // Not OK once the client left (flushing): the player stops with it.
  return gst_app_src_push_buffer(GST_APP_SRC(player->appsrc), buf);
}

gboolean on_player_message(GstBus *, GstMessage *msg, gpointer data) {
  auto *player = static_cast<Player *>(data);
  switch (GST_MESSAGE_TYPE(msg)) {
    case GST_MESSAGE_EOS:
      if (player->loop) {
        gst_element_seek_simple(
            player->pipeline, GST_FORMAT_TIME,
            static_cast<GstSeekFlags>(GST_SEEK_FLAG_FLUSH | GST_SEEK_FLAG_KEY_UNIT), 0);
      } else {
        gst_app_src_end_of_stream(GST_APP_SRC(player->appsrc));
      }
      break;
    case GST_MESSAGE_ERROR: {
      GError *err = nullptr;
      gst_message_parse_error(msg, &err, nullptr);
      std::fprintf(stderr, "reading the video: %s\n", err->message);
      g_error_free(err);
      gst_app_src_end_of_stream(GST_APP_SRC(player->appsrc));
      break;
    }
    default:
      break;
  }
  return G_SOURCE_CONTINUE;
}

void stop_player(Player *player) {
  if (player->bus_watch) g_source_remove(player->bus_watch);
  gst_element_set_state(player->pipeline, GST_STATE_NULL);
  gst_object_unref(player->pipeline);
  gst_object_unref(player->appsrc);
  delete player;
}

void on_media_configure(GstRTSPMediaFactory *, GstRTSPMedia *media, gpointer data) {
  const auto *opts = static_cast<const Options *>(data);
  GstElement *bin = gst_rtsp_media_get_element(media);
  auto *player = new Player();
  player->appsrc = gst_bin_get_by_name(GST_BIN(bin), "camera");
  gst_object_unref(bin);
  player->loop = opts->loop;
  gchar *location = g_strescape(opts->video.c_str(), nullptr);
  const std::string desc = std::string("filesrc location=\"") + location +
                           "\" ! decodebin ! videoconvert ! appsink name=frames sync=true "
                           "max-buffers=1 drop=true";
  g_free(location);
  GError *err = nullptr;
  player->pipeline = gst_parse_launch(desc.c_str(), &err);
  if (!player->pipeline) {
    std::fprintf(stderr, "player: %s\n", err ? err->message : "?");
    g_clear_error(&err);
    gst_object_unref(player->appsrc);
    delete player;
    return;
  }
  GstElement *frames = gst_bin_get_by_name(GST_BIN(player->pipeline), "frames");
  GstAppSinkCallbacks callbacks = {};
  callbacks.new_sample = on_frame;
  gst_app_sink_set_callbacks(GST_APP_SINK(frames), &callbacks, player, nullptr);
  gst_object_unref(frames);
  GstBus *bus = gst_element_get_bus(player->pipeline);
  player->bus_watch = gst_bus_add_watch(bus, on_player_message, player);
  gst_object_unref(bus);
  // Stopped when the media is (the client left or the server shuts down).
  g_signal_connect(media, "unprepared", G_CALLBACK(+[](GstRTSPMedia *, gpointer p) {
                     stop_player(static_cast<Player *>(p));
                   }),
                   player);
  gst_element_set_state(player->pipeline, GST_STATE_PLAYING);
}

}  // namespace

int main(int argc, char **argv) {
  gchar *address = nullptr;
  gchar *port = nullptr;
  gboolean loop = FALSE;
  const GOptionEntry entries[] = {
      {"address", 0, 0, G_OPTION_ARG_STRING, &address,
       "Address to bind (default 127.0.0.1; 0.0.0.0: all)", "ADDR"},
      {"port", 0, 0, G_OPTION_ARG_STRING, &port, "Port (default 8554)", "PORT"},
      {"loop", 0, 0, G_OPTION_ARG_NONE, &loop, "Play the file again from the start at its end",
       nullptr},
      {nullptr, 0, 0, G_OPTION_ARG_NONE, nullptr, nullptr, nullptr}};
  GOptionContext *context =
      g_option_context_new("[VIDEO] [PORT] - serve a video annotated with poses over RTSP");
  g_option_context_add_main_entries(context, entries, nullptr);
  g_option_context_add_group(context, gst_init_get_option_group());
  GError *err = nullptr;
  if (!g_option_context_parse(context, &argc, &argv, &err)) {
    std::fprintf(stderr, "%s\n", err->message);
    return 2;
  }
  g_option_context_free(context);
#ifdef POSE_PLUGIN_DIR
  gst_registry_scan_path(gst_registry_get(), POSE_PLUGIN_DIR);
#endif
#ifdef POSE_SOURCE_MODEL_DIR
  {  // built, not installed: the source tree's models/ too
    const gchar *dirs = g_getenv("GST_POSE_MODEL_DIR");
    gchar *path = dirs && *dirs ? g_strconcat(dirs, ":", POSE_SOURCE_MODEL_DIR, nullptr)
                                : g_strdup(POSE_SOURCE_MODEL_DIR);
    g_setenv("GST_POSE_MODEL_DIR", path, TRUE);
    g_free(path);
  }
#endif
  if (argc > 3) {
    std::fprintf(stderr, "too many arguments: %s [OPTIONS] [VIDEO] [PORT]\n", argv[0]);
    return 2;
  }
  // The port: --port or the second argument (the same if both are given).
  if (argc > 2) {
    if (port && g_strcmp0(port, argv[2]) != 0) {
      std::fprintf(stderr, "two ports given: --port %s and %s\n", port, argv[2]);
      return 2;
    }
    g_free(port);
    port = g_strdup(argv[2]);
  }
  if (port) {
    guint64 number = 0;
    if (!g_ascii_string_to_unsigned(port, 10, 0, 65535, &number, nullptr)) {
      std::fprintf(stderr, "port '%s' is not a number from 0 to 65535\n", port);
      return 2;
    }
  }
  Options opts;
  opts.video = argc > 1 ? argv[1] : "";
  opts.loop = loop;
#ifdef POSE_DEFAULT_VIDEO
  if (opts.video.empty()) opts.video = POSE_DEFAULT_VIDEO;
#endif
  const std::string bind = address ? address : "127.0.0.1";
  const std::string service = port ? port : "8554";
  if (opts.video.empty()) {
    std::fprintf(stderr, "usage: %s [--address ADDR] [--port PORT] [--loop] VIDEO [PORT]\n",
                 argv[0]);
    return 2;
  }
  if (!g_file_test(opts.video.c_str(), G_FILE_TEST_EXISTS)) {
    std::fprintf(stderr, "video '%s' not found\n", opts.video.c_str());
    return 1;
  }
  if (!gst_element_factory_find("posepaf")) {
    std::fprintf(stderr,
                 "the pose plugin of the build tree did not load (`gst-inspect-1.0 -b` lists the "
                 "plugins that failed to load)\n");
    return 1;
  }

  GMainLoop *main_loop = g_main_loop_new(nullptr, FALSE);
  GstRTSPServer *server = gst_rtsp_server_new();
  gst_rtsp_server_set_address(server, bind.c_str());
  gst_rtsp_server_set_service(server, service.c_str());

  // appsrc: live, stamped on arrival, at most one frame waiting (older ones
  // dropped): what the network takes is at most one frame behind the file.
  const std::string launch =
      "( appsrc name=camera is-live=true do-timestamp=true format=time max-buffers=1 "
      "leaky-type=downstream ! videoconvert ! posepaf ! poseparse ! poseoverlay ! videoconvert ! "
      "x264enc tune=zerolatency speed-preset=veryfast ! rtph264pay name=pay0 pt=96 "
      "config-interval=-1 )";
  GstRTSPMediaFactory *factory = gst_rtsp_media_factory_new();
  gst_rtsp_media_factory_set_launch(factory, launch.c_str());
  g_signal_connect(factory, "media-configure", G_CALLBACK(on_media_configure), &opts);
  GstRTSPMountPoints *mounts = gst_rtsp_server_get_mount_points(server);
  gst_rtsp_mount_points_add_factory(mounts, "/pose", factory);
  g_object_unref(mounts);

  if (gst_rtsp_server_attach(server, nullptr) == 0) {
    std::fprintf(stderr, "could not listen on %s:%s (port in use?)\n", bind.c_str(),
                 service.c_str());
    return 1;
  }
  // The bound port (port 0: one the system chose).
  std::printf("serving %s annotated at rtsp://%s:%d/pose%s\n", opts.video.c_str(), bind.c_str(),
              gst_rtsp_server_get_bound_port(server), opts.loop ? " (looping)" : "");
  std::fflush(stdout);
  g_main_loop_run(main_loop);
  g_object_unref(server);
  g_main_loop_unref(main_loop);
  g_free(address);
  g_free(port);
  return 0;
}
