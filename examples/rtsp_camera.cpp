// rtsp_camera: serves a video file over RTSP as a looping live camera would,
// with no pose processing on the server: a stand-in for a real camera in
// tests and benchmarks (tests/run, scripts/bench-cameras.sh).
//
//   rtsp_camera [--address ADDR] [--port PORT] [--mount PATH] [--width W --height H] [--fps F] [VIDEO]
//     (defaults: 127.0.0.1, 8554, /camera, the file's size, 25 fps, the shared video)
//   then: gst-launch-1.0 rtspsrc location=rtsp://127.0.0.1:8554/camera latency=200 ! decodebin ! autovideosink
//
// A "player" pipeline decodes the file in real time (its appsink syncs to the
// clock), scales it and sets its frame rate, and starts again at the end; each
// frame, timestamps cleared, goes to the media's live appsrc (do-timestamp:
// the frame's time is when it arrives), then x264enc (ultrafast, zerolatency,
// one key frame a second) and rtph264pay. The media is shared: every client
// sees the same camera, encoded once. It prints "serving ..." once it listens.
#include <gst/app/gstappsink.h>
#include <gst/app/gstappsrc.h>
#include <gst/gst.h>
#include <gst/rtsp-server/rtsp-server.h>

#include <cstdio>
#include <string>

namespace {

struct Options {
  std::string video;
  int width = 0, height = 0;  // 0: the file's
  int fps = 25;
};

// The camera's file reader, feeding its media's appsrc.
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
  player->loop = true;
  gchar *location = g_strescape(opts->video.c_str(), nullptr);
  std::string caps = "video/x-raw,format=I420,framerate=" + std::to_string(opts->fps) + "/1";
  if (opts->width > 0 && opts->height > 0)
    caps += ",width=" + std::to_string(opts->width) + ",height=" + std::to_string(opts->height);
  const std::string desc = std::string("filesrc location=\"") + location +
                           "\" ! decodebin ! videoconvert ! videoscale ! videorate ! " + caps +
                           " ! appsink name=frames sync=true max-buffers=1 drop=true";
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
  g_signal_connect(media, "unprepared", G_CALLBACK(+[](GstRTSPMedia *, gpointer p) {
                     stop_player(static_cast<Player *>(p));
                   }),
                   player);
  gst_element_set_state(player->pipeline, GST_STATE_PLAYING);
}

}  // namespace

int main(int argc, char **argv) {
  gchar *address = nullptr, *mount = nullptr;
  gint port = 8554, width = 0, height = 0, fps = 25;
  const GOptionEntry entries[] = {
      {"address", 0, 0, G_OPTION_ARG_STRING, &address,
       "Address to bind (default 127.0.0.1; 0.0.0.0: all)", "ADDR"},
      {"port", 0, 0, G_OPTION_ARG_INT, &port, "Port (default 8554)", "PORT"},
      {"mount", 0, 0, G_OPTION_ARG_STRING, &mount, "Path of the stream (default /camera)", "PATH"},
      {"width", 0, 0, G_OPTION_ARG_INT, &width, "Frame width (default: the file's)", "W"},
      {"height", 0, 0, G_OPTION_ARG_INT, &height, "Frame height (default: the file's)", "H"},
      {"fps", 0, 0, G_OPTION_ARG_INT, &fps, "Frames per second (default 25)", "F"},
      {nullptr, 0, 0, G_OPTION_ARG_NONE, nullptr, nullptr, nullptr}};
  GOptionContext *context =
      g_option_context_new("[VIDEO] - serve a video as a looping RTSP camera");
  g_option_context_add_main_entries(context, entries, nullptr);
  g_option_context_add_group(context, gst_init_get_option_group());
  GError *err = nullptr;
  if (!g_option_context_parse(context, &argc, &argv, &err)) {
    std::fprintf(stderr, "%s\n", err->message);
    return 2;
  }
  g_option_context_free(context);
  Options opts;
  opts.video = argc > 1 ? argv[1] : "";
#ifdef POSE_DEFAULT_VIDEO
  if (opts.video.empty()) opts.video = POSE_DEFAULT_VIDEO;
#endif
  opts.width = width;
  opts.height = height;
  opts.fps = fps;
  const std::string bind = address ? address : "127.0.0.1";
  const std::string path = mount ? mount : "/camera";
  if (opts.video.empty() || port <= 0 || port > 65535 || fps <= 0 || (width > 0) != (height > 0) ||
      path.empty() || path[0] != '/') {
    std::fprintf(stderr,
                 "usage: %s [--address ADDR] [--port PORT] [--mount /PATH] [--width W --height H] "
                 "[--fps F] VIDEO\n",
                 argv[0]);
    return 2;
  }
  if (!g_file_test(opts.video.c_str(), G_FILE_TEST_EXISTS)) {
    std::fprintf(stderr, "video '%s' not found\n", opts.video.c_str());
    return 1;
  }

  GMainLoop *main_loop = g_main_loop_new(nullptr, FALSE);
  GstRTSPServer *server = gst_rtsp_server_new();
  gst_rtsp_server_set_address(server, bind.c_str());
  gst_rtsp_server_set_service(server, std::to_string(port).c_str());
  const std::string launch =
      "( appsrc name=camera is-live=true do-timestamp=true format=time max-buffers=1 "
      "leaky-type=downstream ! videoconvert ! x264enc tune=zerolatency speed-preset=ultrafast "
      "key-int-max=" +
      std::to_string(fps) + " ! rtph264pay name=pay0 pt=96 config-interval=-1 )";
  GstRTSPMediaFactory *factory = gst_rtsp_media_factory_new();
  gst_rtsp_media_factory_set_launch(factory, launch.c_str());
  gst_rtsp_media_factory_set_shared(factory, TRUE);
  g_signal_connect(factory, "media-configure", G_CALLBACK(on_media_configure), &opts);
  GstRTSPMountPoints *mounts = gst_rtsp_server_get_mount_points(server);
  gst_rtsp_mount_points_add_factory(mounts, path.c_str(), factory);
  g_object_unref(mounts);
  if (gst_rtsp_server_attach(server, nullptr) == 0) {
    std::fprintf(stderr, "could not listen on %s:%d (port in use?)\n", bind.c_str(), port);
    return 1;
  }
  std::printf("serving %s at rtsp://%s:%d%s (looping, %d fps)\n", opts.video.c_str(), bind.c_str(),
              port, path.c_str(), fps);
  std::fflush(stdout);
  g_main_loop_run(main_loop);
  g_object_unref(server);
  g_main_loop_unref(main_loop);
  g_free(address);
  g_free(mount);
  return 0;
}
