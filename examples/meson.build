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
