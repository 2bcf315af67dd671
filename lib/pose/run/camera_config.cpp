#include "pose/run/camera_config.h"

#include <cerrno>
#include <cstdlib>
#include <set>

namespace pose::run {

namespace {

const char *const kUriSchemes = "file, rtsp, rtsps, rtspt, v4l2, http, https";

std::string where(const std::string &file, const std::string &group, const std::string &key) {
  std::string s = file + ": [" + group + "]";
  if (!key.empty()) s += " key '" + key + "'";
  return s + ": ";
}

bool parse_bool(const std::string &v, bool *out) {
  if (v == "true" || v == "1" || v == "yes" || v == "on") {
    *out = true;
    return true;
  }
  if (v == "false" || v == "0" || v == "no" || v == "off") {
    *out = false;
    return true;
  }
  return false;
}

bool parse_int(const std::string &v, int lo, int hi, int *out) {
  if (v.empty()) return false;
  char *end = nullptr;
  errno = 0;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (errno != 0 || *end != '\0' || n < lo || n > hi) return false;
  *out = static_cast<int>(n);
  return true;
}

bool parse_seconds(const std::string &v, double lo, double hi, double *out) {
  if (v.empty()) return false;
  char *end = nullptr;
  errno = 0;
  const double d = std::strtod(v.c_str(), &end);
  if (errno != 0 || *end != '\0' || !(d >= lo && d <= hi)) return false;
  *out = d;
  return true;
}

std::string file_path_of(const std::string &uri) {
  // file:///a/b -> /a/b; percent-escapes are left to the tool's GLib check.
  return uri.substr(7);
}

CameraConfig defaults_for(const std::string &name, const RunDefaults &d) {
  CameraConfig c;
  c.name = name;
  if (d.mqtt) c.mqtt_topic = "gst-pose/{camera}/poses";
  if (!d.json_dir.empty()) c.json_file = d.json_dir + "/" + name + ".jsonl";
  return c;
}

// The checks that need the outside world, after the keys were read.
bool check_camera(const std::string &file, const CameraConfig &c, const std::string &uri_key,
                  const Environment &env, std::string *error) {
  if (c.uri.rfind("file://", 0) == 0 && env.file_exists && !env.file_exists(file_path_of(c.uri))) {
    *error = where(file, c.name, uri_key) + "'" + c.uri + "': no such file";
    return false;
  }
  if (env.model_problem) {
    const std::string why = env.model_problem(c.model);
    if (!why.empty()) {
      *error = where(file, c.name, "model") + why;
      return false;
    }
  }
  if (c.backoff_min_s > c.backoff_max_s) {
    *error = where(file, c.name, "backoff-min") + "is larger than backoff-max";
    return false;
  }
  if (!c.record_dir.empty() && env.dir_usable && !env.dir_usable(c.record_dir)) {
    *error = where(file, c.name, "record") + "'" + c.record_dir + "' is not a usable folder";
    return false;
  }
  return true;
}

}  // namespace

const std::vector<std::string> &camera_keys() {
  static const std::vector<std::string> keys = {"uri",           "live",
                                                "model",         "inference-interval",
                                                "tracking",      "overlay",
                                                "mqtt-topic",    "json",
                                                "record",        "segment-seconds",
                                                "restream",      "stall-timeout",
                                                "start-timeout", "backoff-min",
                                                "backoff-max",   "max-queued"};
  return keys;
}

bool valid_camera_name(const std::string &name) {
  if (name.empty() || name[0] == '.') return false;
  for (char ch : name) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '-' || ch == '_' || ch == '.';
    if (!ok) return false;
  }
  return true;
}

bool classify_uri(const std::string &uri, bool *live, std::string *why) {
  const size_t colon = uri.find("://");
  if (colon == std::string::npos || colon == 0) {
    *why = "'" + uri + "' is not a URI (write scheme://..., one of " + kUriSchemes + ")";
    return false;
  }
  const std::string scheme = uri.substr(0, colon);
  const std::string rest = uri.substr(colon + 3);
  if (scheme == "file") {
    if (rest.empty() || rest[0] != '/') {
      *why = "'" + uri + "' is not an absolute file URI (file:///path)";
      return false;
    }
    *live = false;
    return true;
  }
  if (scheme == "rtsp" || scheme == "rtsps" || scheme == "rtspt" || scheme == "http" ||
      scheme == "https") {
    const std::string host = rest.substr(0, rest.find('/'));
    if (host.empty() || host.front() == ':') {
      *why = "'" + uri + "' has no host";
      return false;
    }
    *live = true;
    return true;
  }
  if (scheme == "v4l2") {
    if (rest.empty() || rest[0] != '/') {
      *why = "'" + uri + "' names no device (v4l2:///dev/videoN)";
      return false;
    }
    *live = true;
    return true;
  }
  *why =
      "'" + uri + "' is not a camera URI (scheme '" + scheme + "'; use one of " + kUriSchemes + ")";
  return false;
}

std::vector<std::pair<std::string, int>> scan_group_headers(const std::string &text) {
  std::vector<std::pair<std::string, int>> headers;
  int line = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    ++line;
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string l = text.substr(pos, end - pos);
    while (!l.empty() && (l.back() == '\r' || l.back() == ' ' || l.back() == '\t')) l.pop_back();
    size_t start = l.find_first_not_of(" \t");
    if (start != std::string::npos && l[start] == '[' && l.back() == ']')
      headers.emplace_back(l.substr(start + 1, l.size() - start - 2), line);
    if (end == text.size()) break;
    pos = end + 1;
  }
  return headers;
}

bool build_cameras(const std::string &file, const std::vector<RawGroup> &groups,
                   const RunDefaults &defaults, const Environment &env,
                   std::vector<CameraConfig> *cameras, std::string *error) {
  std::set<std::string> names;
  for (const CameraConfig &c : *cameras) names.insert(c.name);
  const std::vector<std::string> &known = camera_keys();
  for (const RawGroup &g : groups) {
    if (!valid_camera_name(g.name)) {
      *error = file + (g.line ? ":" + std::to_string(g.line) : "") + ": [" + g.name +
               "]: a camera name is made of letters, digits, '-', '_' and '.' (it names MQTT "
               "topics and files)";
      return false;
    }
    if (!names.insert(g.name).second) {
      *error = file + (g.line ? ":" + std::to_string(g.line) : "") + ": [" + g.name +
               "]: a second camera with this name (camera names must be unique)";
      return false;
    }
    CameraConfig c = defaults_for(g.name, defaults);
    bool have_uri = false, have_live = false;
    bool live_value = false;
    for (const auto &[key, value] : g.keys) {
      bool found = false;
      for (const std::string &k : known) found = found || k == key;
      if (!found) {
        std::string list;
        for (const std::string &k : known) list += (list.empty() ? "" : ", ") + k;
        *error = where(file, g.name, key) + "unknown key (a camera has: " + list + ")";
        return false;
      }
      const std::string bad = where(file, g.name, key) + "'" + value + "' ";
      if (key == "uri") {
        std::string why;
        if (!classify_uri(value, &c.live, &why)) {
          *error = where(file, g.name, key) + why;
          return false;
        }
        c.uri = value;
        have_uri = true;
      } else if (key == "live") {
        if (!parse_bool(value, &live_value)) {
          *error = bad + "is not true or false";
          return false;
        }
        have_live = true;
      } else if (key == "model") {
        if (value.empty()) {
          *error = where(file, g.name, key) + "is empty (a model name such as default, or a file)";
          return false;
        }
        c.model = value;
      } else if (key == "inference-interval") {
        if (!parse_int(value, 1, 1000, &c.inference_interval)) {
          *error = bad + "is not a whole number from 1 to 1000";
          return false;
        }
      } else if (key == "tracking" || key == "overlay" || key == "restream") {
        bool *target = key == "tracking"  ? &c.tracking
                       : key == "overlay" ? &c.overlay
                                          : &c.restream;
        if (!parse_bool(value, target)) {
          *error = bad + "is not true or false";
          return false;
        }
      } else if (key == "mqtt-topic") {
        c.mqtt_topic = value;
      } else if (key == "json") {
        c.json_file = value;
      } else if (key == "record") {
        c.record_dir = value;
      } else if (key == "segment-seconds") {
        if (!parse_int(value, 1, 86400, &c.segment_seconds)) {
          *error = bad + "is not a whole number of seconds from 1 to 86400";
          return false;
        }
      } else if (key == "stall-timeout" || key == "start-timeout" || key == "backoff-min" ||
                 key == "backoff-max") {
        double *target = key == "stall-timeout"   ? &c.stall_timeout_s
                         : key == "start-timeout" ? &c.start_timeout_s
                         : key == "backoff-min"   ? &c.backoff_min_s
                                                  : &c.backoff_max_s;
        if (!parse_seconds(value, 0.05, 86400.0, target)) {
          *error = bad + "is not a number of seconds from 0.05 to 86400";
          return false;
        }
      } else if (key == "max-queued") {
        if (!parse_int(value, 1, 10000000, &c.max_queued)) {
          *error = bad + "is not a whole number from 1 to 10000000";
          return false;
        }
      }
    }
    if (!have_uri) {
      *error = where(file, g.name, "uri") + "missing (every camera needs a uri)";
      return false;
    }
    if (have_live) c.live = live_value;
    if (!check_camera(file, c, "uri", env, error)) return false;
    cameras->push_back(std::move(c));
  }
  return true;
}

bool cameras_from_uris(const std::vector<std::string> &uris, int first_index,
                       const RunDefaults &defaults, const Environment &env,
                       std::vector<CameraConfig> *cameras, std::string *error) {
  std::vector<RawGroup> groups;
  for (size_t i = 0; i < uris.size(); ++i) {
    RawGroup g;
    g.name = "cam" + std::to_string(first_index + static_cast<int>(i));
    g.keys.emplace_back("uri", uris[i]);
    groups.push_back(std::move(g));
  }
  return build_cameras("command line", groups, defaults, env, cameras, error);
}

}  // namespace pose::run
