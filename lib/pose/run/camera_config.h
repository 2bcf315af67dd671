// gst-pose-run's cameras: what one camera is (its source, its processing and
// its outputs) and the checks made on a configuration before anything starts.
// Plain C++ (no GStreamer, no GLib): tools/gst_pose_run.cpp reads the GKeyFile
// and hands each group over as a list of key/value pairs.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace pose::run {

// One camera group as read from a config file: its name, the line of its
// "[name]" header (0 when it did not come from a file) and its keys in order.
struct RawGroup {
  std::string name;
  int line = 0;
  std::vector<std::pair<std::string, std::string>> keys;
};

struct CameraConfig {
  std::string name;               // the group name, or cam0, cam1, ... for command-line URIs
  std::string uri;                // file://, rtsp://, rtsps://, v4l2://, http://, https://
  bool live = false;              // rtsp, v4l2, http: reconnected when it ends or stalls
  std::string model = "default";  // a model name (posepaf's model) or a file
  int inference_interval = 1;
  bool tracking = true;
  bool overlay = false;  // draw the skeletons on what is recorded and re-streamed
  // Outputs. Empty: none.
  std::string mqtt_topic;  // "gst-pose/{camera}/poses" by default when --mqtt is given
  std::string json_file;   // appended to, across reconnects
  std::string record_dir;  // MP4 segments (splitmuxsink) written into this folder
  int segment_seconds = 60;
  bool restream = false;  // re-stream (overlaid when overlay) at rtsp://HOST:PORT/<name>
  // Reconnection.
  double stall_timeout_s = 10.0;  // no frame for this long: torn down and rebuilt
  // The first frame of a build may take longer (the model loads, the camera
  // answers RTSP, the first key frame): no frame within this, rebuilt too.
  double start_timeout_s = 30.0;
  double backoff_min_s = 1.0;
  double backoff_max_s = 30.0;
  int max_queued = 1000;  // MQTT messages kept while the broker is away
};

// Settings given on the command line that shape each camera's defaults.
struct RunDefaults {
  std::string json_dir;  // --json-dir: <dir>/<camera>.jsonl
  bool mqtt = false;     // --mqtt: every camera publishes to gst-pose/<camera>/poses
};

// What the configuration checks need to ask the outside world; the tool gives
// real file and model look-ups, the tests their own.
struct Environment {
  bool (*file_exists)(const std::string &path) = nullptr;
  bool (*dir_usable)(const std::string &path) = nullptr;  // exists, or can be created
  // Empty when the model name or file is found, else why not (one sentence).
  std::string (*model_problem)(const std::string &model) = nullptr;
};

// The keys a camera group may have, for --help and the unknown-key error.
const std::vector<std::string> &camera_keys();

// Checks every group and builds the cameras; on the first problem returns
// false with *error naming the file, the group, the key and what is wrong,
// e.g. "cams.conf: [door] key 'uri': 'ftp://x' is not a camera URI (...)".
// Duplicate names are an error (groups and command-line URIs alike).
bool build_cameras(const std::string &file, const std::vector<RawGroup> &groups,
                   const RunDefaults &defaults, const Environment &env,
                   std::vector<CameraConfig> *cameras, std::string *error);

// Cameras for command-line URIs, named cam<first_index>, cam<first_index+1>,
// ...: the same checks with "command line" for the file.
bool cameras_from_uris(const std::vector<std::string> &uris, int first_index,
                       const RunDefaults &defaults, const Environment &env,
                       std::vector<CameraConfig> *cameras, std::string *error);

// Whether a URI names a camera source the runner can open, and if so whether
// it is live; *why says what is wrong otherwise.
bool classify_uri(const std::string &uri, bool *live, std::string *why);

// "[name]" header lines in config text, in order, with their line numbers:
// GKeyFile merges a repeated group silently, so duplicates are found here.
std::vector<std::pair<std::string, int>> scan_group_headers(const std::string &text);

// A camera name usable as an MQTT topic level and a file name: letters,
// digits, '-', '_' and '.' (not starting with '.').
bool valid_camera_name(const std::string &name);

}  // namespace pose::run
