// poseimport: what posemeta wrote comes back as the same people (JSON lines
// and OpenPose folders, synthetic frames and the real model on tfpose-p3.jpg),
// rescaled to the video's size; a meta already on a buffer is replaced, a
// frame the file lacks keeps its own; bad input is a specific error. The real
// model part is skipped (not failed) without the model or the shared data.
// C++ headers first: gstcheck.h defines a fail() macro.
#include <string>
#include <vector>

#include "pose_test_paths.h"
#include "pose_test_tempdir.h"

#include <glib/gstdio.h>
#include <gst/app/gstappsink.h>
#include <gst/app/gstappsrc.h>
#include <gst/check/gstcheck.h>
#include <gst/pose/pose_json.h>
#include <gst/pose/pose_meta.h>

namespace {

constexpr int kWidth = 64, kHeight = 48;

std::string caps(int width, int height) {
  return "video/x-raw,format=RGBA,width=" + std::to_string(width) +
         ",height=" + std::to_string(height) + ",framerate=10/1";
}

// Frame i has i % 3 people (frame 0 none, pushed without a meta), person j
// tracked as id 10 + j, keypoints 0..2 at (i + j + k/4, 10 + k).
GstBuffer *make_frame(int i, int width, int height, bool with_meta) {
  GstBuffer *buf = gst_buffer_new_allocate(nullptr, width * height * 4, nullptr);
  gst_buffer_memset(buf, 0, 0, width * height * 4);
  GST_BUFFER_PTS(buf) = i * GST_SECOND / 10;
  GST_BUFFER_DURATION(buf) = GST_SECOND / 10;
  if (!with_meta || i % 3 == 0) return buf;
  GstPoseMeta *meta = gst_buffer_add_pose_meta_from_name(buf, "coco-18", width, height);
  for (int j = 0; j < i % 3; ++j) {
    guint p = gst_pose_meta_add_person(meta, 10 + j, 0.5f + j);
    for (guint k = 0; k < 3; ++k) {
      GstPoseKeypoint kp{i + j + k / 4.f, 10.f + k, 0.25f * (k + 1), TRUE};
      gst_pose_meta_set_keypoint(meta, p, k, &kp);
    }
    gst_pose_meta_update_person_bbox(meta, p);
  }
  return buf;
}

struct RunResult {
  std::string error;  // message | debug of the ERROR, empty if none
  std::vector<std::string> warnings;
  std::vector<GstBuffer *> out;
  RunResult() = default;
  RunResult(const RunResult &) = delete;
  ~RunResult() {
    for (GstBuffer *b : out) gst_buffer_unref(b);
  }
};

std::string text_of(GstMessage *msg) {
  GError *e = nullptr;
  gchar *dbg = nullptr;
  if (GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR)
    gst_message_parse_error(msg, &e, &dbg);
  else
    gst_message_parse_warning(msg, &e, &dbg);
  std::string text = std::string(e->message) + " | " + (dbg ? dbg : "");
  g_error_free(e);
  g_free(dbg);
  return text;
}

// Runs `desc`, which ends in "appsink name=sink"; with an "appsrc name=src"
// in it, pushes `in` (taking them) then EOS. Collects the output buffers and
// the first error, until EOS or that error.
void run(const std::string &desc, std::vector<GstBuffer *> in, RunResult *r) {
  GError *err = nullptr;
  GstElement *pipe = gst_parse_launch(desc.c_str(), &err);
  fail_unless(pipe != nullptr && !err, "%s: %s", desc.c_str(), err ? err->message : "");
  GstElement *src = gst_bin_get_by_name(GST_BIN(pipe), "src");
  GstElement *sink = gst_bin_get_by_name(GST_BIN(pipe), "sink");
  GstBus *bus = gst_element_get_bus(pipe);
  if (gst_element_set_state(pipe, GST_STATE_PLAYING) != GST_STATE_CHANGE_FAILURE && src) {
    for (GstBuffer *b : in)
      if (gst_app_src_push_buffer(GST_APP_SRC(src), b) != GST_FLOW_OK) break;
    in.clear();
    gst_app_src_end_of_stream(GST_APP_SRC(src));
  }
  for (GstBuffer *b : in) gst_buffer_unref(b);  // not pushed
  for (bool done = false; !done;) {
    if (GstSample *sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 0)) {
      r->out.push_back(gst_buffer_ref(gst_sample_get_buffer(sample)));
      gst_sample_unref(sample);
      continue;
    }
    GstMessage *msg = gst_bus_timed_pop_filtered(
        bus, 100 * GST_MSECOND,
        static_cast<GstMessageType>(GST_MESSAGE_ERROR | GST_MESSAGE_WARNING | GST_MESSAGE_EOS));
    if (!msg) continue;
    switch (GST_MESSAGE_TYPE(msg)) {
      case GST_MESSAGE_ERROR:
        r->error = text_of(msg);
        done = true;
        break;
      case GST_MESSAGE_WARNING:
        r->warnings.push_back(text_of(msg));
        break;
      default:
        done = true;  // EOS
    }
    gst_message_unref(msg);
  }
  while (GstSample *sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 0)) {
    r->out.push_back(gst_buffer_ref(gst_sample_get_buffer(sample)));
    gst_sample_unref(sample);
  }
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(bus);
  if (src) gst_object_unref(src);
  gst_object_unref(sink);
  gst_object_unref(pipe);
}

std::vector<GstBuffer *> frames(int n, int width, int height, bool with_meta) {
  std::vector<GstBuffer *> v;
  for (int i = 0; i < n; ++i) v.push_back(make_frame(i, width, height, with_meta));
  return v;
}

std::string appsrc(int width, int height) {
  return "appsrc name=src format=time caps=" + caps(width, height) + " ! ";
}

const char *const kSink = " ! appsink name=sink sync=false";

// The people of `got` are those of `want`, to the bit: ids, scores, boxes,
// prediction flags and every keypoint; `scale` maps want's coordinates to
// got's. OpenPose files hold neither scores nor boxes (check_scores false).
void expect_same_people(const GstPoseMeta *want, const GstPoseMeta *got, float scale,
                        bool check_scores, const char *what) {
  fail_unless(got != nullptr, "%s: no meta", what);
  const guint n = want ? gst_pose_meta_get_n_people(want) : 0;
  fail_unless_equals_int(gst_pose_meta_get_n_people(got), n);
  if (!want) return;
  fail_unless_equals_string(gst_pose_meta_get_layout_name(got),
                            gst_pose_meta_get_layout_name(want));
  for (guint p = 0; p < n; ++p) {
    fail_unless_equals_int(gst_pose_meta_get_person_id(got, p),
                           gst_pose_meta_get_person_id(want, p));
    if (check_scores) {
      fail_unless(gst_pose_meta_get_person_score(got, p) == gst_pose_meta_get_person_score(want, p),
                  "%s: person %u score %g, want %g", what, p,
                  gst_pose_meta_get_person_score(got, p), gst_pose_meta_get_person_score(want, p));
      gfloat wb[4], gb[4];
      gst_pose_meta_get_person_bbox(want, p, &wb[0], &wb[1], &wb[2], &wb[3]);
      gst_pose_meta_get_person_bbox(got, p, &gb[0], &gb[1], &gb[2], &gb[3]);
      for (int i = 0; i < 4; ++i)
        fail_unless(gb[i] == wb[i] * scale, "%s: person %u box[%d] %g, want %g", what, p, i, gb[i],
                    wb[i] * scale);
      fail_unless_equals_int(gst_pose_meta_get_person_predicted(got, p),
                             gst_pose_meta_get_person_predicted(want, p));
    }
    guint nw = 0, ng = 0;
    const GstPoseKeypoint *kw = gst_pose_meta_get_keypoints(want, p, &nw);
    const GstPoseKeypoint *kg = gst_pose_meta_get_keypoints(got, p, &ng);
    fail_unless_equals_int(ng, nw);
    for (guint k = 0; k < nw; ++k) {
      fail_unless_equals_int(kg[k].visible, kw[k].visible);
      if (!kw[k].visible) continue;
      fail_unless(kg[k].x == kw[k].x * scale && kg[k].y == kw[k].y * scale &&
                      kg[k].confidence == kw[k].confidence,
                  "%s: person %u keypoint %u (%g, %g, %g), want (%g, %g, %g)", what, p, k, kg[k].x,
                  kg[k].y, kg[k].confidence, kw[k].x * scale, kw[k].y * scale, kw[k].confidence);
    }
  }
}

}  // namespace

GST_START_TEST(test_element_registered) {
  GstElementFactory *f = gst_element_factory_find("poseimport");
  fail_unless(f != nullptr, "no poseimport element");
  fail_unless_equals_string(gst_element_factory_get_metadata(f, GST_ELEMENT_METADATA_KLASS),
                            "Filter/Metadata/Video");
  gst_object_unref(f);
  GstElement *imp = gst_element_factory_make("poseimport", nullptr);
  GstElement *meta = gst_element_factory_make("posemeta", nullptr);
  // Its own type, not the meta's; default names follow the factory.
  fail_unless_equals_string(G_OBJECT_TYPE_NAME(imp), "GstPoseImport");
  gchar *name = gst_object_get_name(GST_OBJECT(imp));
  fail_unless(g_str_has_prefix(name, "poseimport"), "%s", name);
  g_free(name);
  // format= means the same on both elements: one enum type.
  GParamSpec *a = g_object_class_find_property(G_OBJECT_GET_CLASS(imp), "format");
  GParamSpec *b = g_object_class_find_property(G_OBJECT_GET_CLASS(meta), "format");
  fail_unless(a && b && a->value_type == b->value_type);
  // No export properties on the importer.
  fail_if(g_object_class_find_property(G_OBJECT_GET_CLASS(imp), "post-messages"));
  fail_if(g_object_class_find_property(G_OBJECT_GET_CLASS(imp), "mode"));
  gst_object_unref(imp);
  gst_object_unref(meta);
}
GST_END_TEST;

// posemeta writes 8 frames, poseimport puts them back on bare frames: the
// same people, to the bit, on the frames they came from.
GST_START_TEST(test_json_lines_round_trip) {
  PoseTestTempDir dir;
  const std::string path = dir.file("saved.jsonl");
  RunResult exported;
  run(appsrc(kWidth, kHeight) + "posemeta location=" + path + kSink,
      frames(8, kWidth, kHeight, true), &exported);
  fail_unless(exported.error.empty(), "%s", exported.error.c_str());
  fail_unless_equals_int(exported.out.size(), 8);

  RunResult imported;
  run(appsrc(kWidth, kHeight) + "poseimport location=" + path + kSink,
      frames(8, kWidth, kHeight, false), &imported);
  fail_unless(imported.error.empty(), "%s", imported.error.c_str());
  fail_unless(imported.warnings.empty(), "%s", imported.warnings[0].c_str());
  fail_unless_equals_int(imported.out.size(), 8);
  for (int i = 0; i < 8; ++i) {
    const GstPoseMeta *got = gst_buffer_get_pose_meta(imported.out[i]);
    fail_unless(got != nullptr, "frame %d: nothing attached", i);
    fail_unless_equals_int(gst_pose_meta_get_width(got), kWidth);
    fail_unless_equals_int(gst_pose_meta_get_height(got), kHeight);
    expect_same_people(gst_buffer_get_pose_meta(exported.out[i]), got, 1.f, true, "json");
    // Only the meta changes: the pixels and timestamps are the video's.
    fail_unless_equals_uint64(GST_BUFFER_PTS(imported.out[i]), i * GST_SECOND / 10);
  }
}
GST_END_TEST;

// The same through an OpenPose folder (ids and keypoints; the format has no
// scores or boxes), and onto a video twice the size: coordinates doubled
// for JSON lines (which store their frame size), as the video's pixels for
// OpenPose (which do not).
GST_START_TEST(test_openpose_round_trip_and_rescale) {
  PoseTestTempDir dir;
  const std::string folder = dir.file("openpose"), path = dir.file("saved.jsonl");
  RunResult exported;
  run(appsrc(kWidth, kHeight) + "tee name=t ! queue ! posemeta format=openpose location=" + folder +
          " ! fakesink t. ! queue ! posemeta location=" + path + kSink,
      frames(4, kWidth, kHeight, true), &exported);
  fail_unless(exported.error.empty(), "%s", exported.error.c_str());
  fail_unless_equals_int(exported.out.size(), 4);

  RunResult op;
  run(appsrc(kWidth, kHeight) + "poseimport format=openpose location=" + folder + kSink,
      frames(4, kWidth, kHeight, false), &op);
  fail_unless(op.error.empty(), "%s", op.error.c_str());
  fail_unless_equals_int(op.out.size(), 4);
  for (int i = 0; i < 4; ++i) {
    const GstPoseMeta *got = gst_buffer_get_pose_meta(op.out[i]);
    fail_unless(got != nullptr, "frame %d: nothing attached", i);
    fail_unless_equals_int(gst_pose_meta_get_width(got), kWidth);  // the video's
    expect_same_people(gst_buffer_get_pose_meta(exported.out[i]), got, 1.f, false, "openpose");
  }

  RunResult big;
  run(appsrc(2 * kWidth, 2 * kHeight) + "poseimport location=" + path + kSink,
      frames(4, 2 * kWidth, 2 * kHeight, false), &big);
  fail_unless(big.error.empty(), "%s", big.error.c_str());
  fail_unless_equals_int(big.out.size(), 4);
  for (int i = 0; i < 4; ++i) {
    const GstPoseMeta *got = gst_buffer_get_pose_meta(big.out[i]);
    fail_unless(got != nullptr);
    fail_unless_equals_int(gst_pose_meta_get_width(got), 2 * kWidth);
    expect_same_people(gst_buffer_get_pose_meta(exported.out[i]), got, 2.f, true, "rescaled");
  }
}
GST_END_TEST;

// A meta already on a frame is replaced by the file's; a frame the file does
// not have (the stream is longer than the file) keeps the one it had.
GST_START_TEST(test_replaces_meta_and_keeps_frames_the_file_lacks) {
  PoseTestTempDir dir;
  const std::string path = dir.file("two.jsonl");
  {
    RunResult r;
    run(appsrc(kWidth, kHeight) + "posemeta location=" + path + kSink,
        frames(2, kWidth, kHeight, false), &r);  // 2 frames, no people
    fail_unless(r.error.empty(), "%s", r.error.c_str());
  }
  RunResult r;
  std::vector<GstBuffer *> in;
  for (int i = 0; i < 6; ++i) in.push_back(make_frame(i, kWidth, kHeight, true));
  // Frame 0 gets a person of its own too, which the file's empty frame replaces.
  gst_buffer_unref(in[0]);
  in[0] = make_frame(1, kWidth, kHeight, true);
  GST_BUFFER_PTS(in[0]) = 0;
  run(appsrc(kWidth, kHeight) + "poseimport location=" + path + kSink, in, &r);
  fail_unless(r.error.empty(), "%s", r.error.c_str());
  fail_unless_equals_int(r.out.size(), 6);
  for (int i = 0; i < 2; ++i) {
    const GstPoseMeta *m = gst_buffer_get_pose_meta(r.out[i]);
    fail_unless(m != nullptr);
    fail_unless_equals_int(gst_pose_meta_get_n_people(m), 0);  // the file's, not the buffer's
    guint n_metas = 0;
    gpointer state = nullptr;
    while (GstMeta *each = gst_buffer_iterate_meta(r.out[i], &state))
      n_metas += each->info->api == gst_pose_meta_api_get_type();
    fail_unless_equals_int(n_metas, 1);
  }
  for (int i = 2; i < 6; ++i) {
    const GstPoseMeta *m = gst_buffer_get_pose_meta(r.out[i]);
    if (i % 3 == 0) {
      fail_unless(m == nullptr, "frame %d: a meta from nowhere", i);
      continue;
    }
    fail_unless(m != nullptr, "frame %d lost its own meta", i);
    fail_unless_equals_int(gst_pose_meta_get_n_people(m), i % 3);
  }
}
GST_END_TEST;

// Each kind of bad input is an error that says what is wrong with which file.
GST_START_TEST(test_bad_input_errors) {
  PoseTestTempDir dir;
  const std::string src = "videotestsrc num-buffers=2 ! " + caps(kWidth, kHeight) + " ! ";
  struct Case {
    std::string props;
    std::vector<std::string> expect;
  };
  const std::string bad = dir.file("bad.jsonl"), empty_dir = dir.file("empty");
  gchar *good = gst_pose_meta_to_json(nullptr, 0, 0, "coco-18", kWidth, kHeight);
  fail_unless(g_file_set_contents(
      bad.c_str(), (std::string(good) + "\n\n{\"frame\": 1,]\n").c_str(), -1, nullptr));
  g_free(good);
  fail_unless(g_mkdir(empty_dir.c_str(), 0755) == 0);
  const std::vector<Case> cases = {
      {"", {"No location set", "poseimport", "format=openpose"}},
      {"location=" + dir.file("missing.jsonl"), {"missing.jsonl", "No such file"}},
      {"location=" + bad, {"Malformed pose JSON in \"" + bad + "\"", "line 3"}},
      {"location=" + empty_dir, {"\"" + empty_dir + "\" is a directory", "format=openpose"}},
      {"format=openpose location=" + empty_dir,
       {"No OpenPose keypoint files in \"" + empty_dir + "\"", "the folder is empty"}},
      {"format=openpose location=" + dir.file("nowhere"),
       {"Could not open OpenPose JSON directory", "nowhere"}},
  };
  for (const Case &c : cases) {
    RunResult r;
    run(src + "poseimport " + c.props + kSink, {}, &r);
    fail_if(r.error.empty(), "poseimport %s: no error", c.props.c_str());
    for (const std::string &e : c.expect)
      fail_unless(r.error.find(e) != std::string::npos, "poseimport %s: \"%s\" not in: %s",
                  c.props.c_str(), e.c_str(), r.error.c_str());
    fail_unless(r.out.empty(), "poseimport %s: frames went through", c.props.c_str());
  }
}
GST_END_TEST;

// The real model on tfpose-p3.jpg: the 3 people posepaf ! poseparse find,
// saved by posemeta and read back by poseimport onto the same image, are the
// same people to the bit.
GST_START_TEST(test_real_model_round_trip) {
  if (const char *missing = pose_test_missing_data_or_model()) {
    std::printf("skipped: %s\n", missing);
    return;
  }
  PoseTestTempDir dir;
  const std::string path = dir.file("p3.jsonl");
  const std::string decode = "filesrc location=\"" + pose_test_shared_data_dir() +
                             "/images/tfpose-p3.jpg\" ! jpegdec ! videoconvert ! ";
  RunResult found;
  run(decode + "posepaf ! poseparse ! posemeta location=" + path + kSink, {}, &found);
  fail_unless(found.error.empty(), "%s", found.error.c_str());
  fail_unless_equals_int(found.out.size(), 1);
  const GstPoseMeta *want = gst_buffer_get_pose_meta(found.out[0]);
  fail_unless(want && gst_pose_meta_get_n_people(want) == 3, "want the 3 people of tfpose-p3");

  RunResult back;
  run(decode + "poseimport location=" + path + kSink, {}, &back);
  fail_unless(back.error.empty(), "%s", back.error.c_str());
  fail_unless_equals_int(back.out.size(), 1);
  expect_same_people(want, gst_buffer_get_pose_meta(back.out[0]), 1.f, true, "tfpose-p3");
}
GST_END_TEST;

static Suite *poseimport_suite() {
  Suite *s = suite_create("poseimport");
  TCase *tc = tcase_create("general");
  tcase_set_timeout(tc, 180);
  suite_add_tcase(s, tc);
  tcase_add_test(tc, test_element_registered);
  tcase_add_test(tc, test_json_lines_round_trip);
  tcase_add_test(tc, test_openpose_round_trip_and_rescale);
  tcase_add_test(tc, test_replaces_meta_and_keeps_frames_the_file_lacks);
  tcase_add_test(tc, test_bad_input_errors);
  tcase_add_test(tc, test_real_model_round_trip);
  return s;
}

GST_CHECK_MAIN(poseimport)
