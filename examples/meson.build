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
endif

# Many cameras, one broker: the consumer side of examples/many_cameras.sh.
if mosquitto_dep.found()
  pose_mqtt_consumer = executable('pose_mqtt_consumer', 'pose_mqtt_consumer.cpp',
    dependencies : [mosquitto_dep, jsonglib_dep, dependency('glib-2.0'), thread_dep])
endif
# Not in a sanitizer build: gst-launch-1.0 cannot load an ASan-built plugin.
if mosquitto_dep.found() and is_variable('test_env') and get_option('b_sanitize') == 'none'
  test('test_many_cameras', find_program('/usr/bin/python3'),
    args : [files('../tests/examples/test_many_cameras.py'), pose_mqtt_consumer],
    depends : [gstpose_plugin],
    env : test_env,
    timeout : 300,
    is_parallel : false)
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
