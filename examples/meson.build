# The C++ examples. They find the pose plugin in this build tree without
# GST_PLUGIN_PATH (POSE_PLUGIN_DIR), and the shared sample video by default.
# Uninstalled programs: the source tree's models/ (scripts/fetch-model.sh) is
# added to GST_POSE_MODEL_DIR (POSE_SOURCE_MODEL_DIR); examples are not installed.
example_args = ['-DPOSE_PLUGIN_DIR="' + plugin_build_dir + '"',
                '-DPOSE_SOURCE_MODEL_DIR="' + (meson.project_source_root() / 'models') + '"',
                '-DPOSE_DEFAULT_VIDEO="' + (meson.project_source_root() / '..' / 'shared' / 'data' / 'video' / 'video.avi') + '"']

executable('pose_print', 'pose_print.cpp',
  cpp_args : example_args,
  dependencies : [gst_dep, gstvideo_dep, gstpose_dep])

rtsp_server_dep = dependency('gstreamer-rtsp-server-1.0', required : false)
if rtsp_server_dep.found()
  executable('rtsp_serve_pose', 'rtsp_serve_pose.cpp',
    cpp_args : example_args,
    dependencies : [gst_dep, gstapp_dep, rtsp_server_dep])
  # A plain looping camera (no pose processing) for tests and benchmarks.
  rtsp_camera_exe = executable('rtsp_camera', 'rtsp_camera.cpp',
    cpp_args : example_args,
    dependencies : [gst_dep, gstapp_dep, rtsp_server_dep])
endif

# Many cameras, one broker: the consumer side of gst-pose-run --mqtt.
if mosquitto_dep.found()
  pose_mqtt_consumer = executable('pose_mqtt_consumer', 'pose_mqtt_consumer.cpp',
    dependencies : [mosquitto_dep, jsonglib_dep, dependency('glib-2.0'), thread_dep])
endif

# gst-pose-run with the real parts (tests/run/): a real gst-rtsp-server per
# camera (rtsp_camera), a camera's server killed and restarted, mosquitto
# restarted, /metrics scraped, SIGTERM and the recordings, bad configurations.
# Not in a sanitizer build (the runner loads the plugin; rtsp_camera is plain).
if is_variable('gst_pose_run_exe') and is_variable('rtsp_camera_exe') and is_variable('test_env') and get_option('b_sanitize') == 'none'
  test('test_run_config', find_program('/usr/bin/python3'),
    args : [files('../tests/run/test_run_config.py'), gst_pose_run_exe],
    depends : [gstpose_plugin], env : test_env, timeout : 300, is_parallel : false)
  test('test_run_docs', find_program('/usr/bin/python3'),
    args : [files('../tests/run/test_run_docs.py'), gst_pose_run_exe, rtsp_camera_exe],
    depends : [gstpose_plugin], env : test_env, timeout : 300, is_parallel : false)
  test('test_run_cameras', find_program('/usr/bin/python3'),
    args : [files('../tests/run/test_run_cameras.py'), gst_pose_run_exe, rtsp_camera_exe],
    depends : [gstpose_plugin], env : test_env, timeout : 300, is_parallel : false)
  if mosquitto_dep.found()
    # docs/USAGE.md's broker, consumer and runner commands.
    test('test_pose_mqtt_consumer', find_program('/usr/bin/python3'),
      args : [files('../tests/examples/test_pose_mqtt_consumer.py'), pose_mqtt_consumer,
              gst_pose_run_exe],
      depends : [gstpose_plugin], env : test_env, timeout : 300, is_parallel : false)
    test('test_run_mqtt', find_program('/usr/bin/python3'),
      args : [files('../tests/run/test_run_mqtt.py'), gst_pose_run_exe, rtsp_camera_exe],
      depends : [gstpose_plugin], env : test_env, timeout : 300, is_parallel : false)
  endif
endif

# Every example-program command that README.md, docs/USAGE.md, examples/*.md
# and the examples' own comments show, run as written from the source root in
# a clean environment (tests/examples/test_doc_commands.py). Not in a sanitizer
# build: Python and meson devenv cannot load an ASan-built plugin.
if rtsp_server_dep.found() and get_option('b_sanitize') == 'none' and get_option('tests').allowed()
  test('test_doc_commands', find_program('/usr/bin/python3'),
    args : [files('../tests/examples/test_doc_commands.py'), meson.project_build_root(),
            meson.project_source_root()],
    depends : [gstpose_plugin],
    timeout : 300,
    is_parallel : false,
    suite : ['launch-lines'])
endif
