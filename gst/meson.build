# The GStreamer plugin "pose": one file per element, registered in plugin.cpp.
plugin_sources = files('plugin.cpp')
plugin_args = []
foreach element : ['posepaf', 'poseparse', 'poseoverlay', 'posemeta']
  src = 'gst_' + element + '.cpp'
  if fs.exists(src)
    plugin_sources += files(src)
    plugin_args += '-DGST_POSE_HAVE_' + element.to_upper()
  endif
endforeach

gstpose_plugin = library('gstpose', plugin_sources,
  cpp_args : plugin_args,
  include_directories : [config_inc],
  dependencies : [gst_dep, gstbase_dep, gstvideo_dep, jsonglib_dep, opencv_dep, gstpose_dep,
                  pose_core_dep, thread_dep],
  install : true,
  install_dir : plugins_install_dir)
plugin_build_dir = meson.current_build_dir()
