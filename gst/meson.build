# The GStreamer plugin "pose": one file per element, registered in plugin.cpp.

# The elements' static enum types: their registrations are generated from the
# C enums of pose_enums.h. Templates rather than mkenums_simple so that each
# value keeps its description (see the header).
pose_enum_types = gnome.mkenums('pose_enum_types',
  sources : 'pose_enums.h',
  c_template : 'pose_enum_types.c.in',
  h_template : 'pose_enum_types.h.in')

plugin_sources = files('plugin.cpp', 'gst_posepaf.cpp', 'gst_poseparse.cpp',
                       'gst_poseoverlay.cpp', 'gst_posemeta.cpp', 'posemeta_mqtt.cpp',
                       'posemeta_openpose.cpp', 'posepaf_frame_queue.cpp',
                       'gst_poseimport.cpp', 'pose_import_frames.cpp',
                       'gst_posetrack.cpp', 'gst_posehand.cpp', 'gst_poseface.cpp')

gstpose_plugin = library('gstpose', plugin_sources, pose_enum_types,
  include_directories : [config_inc],
  dependencies : [gst_dep, gstbase_dep, gstvideo_dep, jsonglib_dep, opencv_dep, gstpose_dep,
                  pose_core_dep, thread_dep] + pose_mqtt_deps,
  # Only gst_plugin_pose_get_desc (GST_PLUGIN_EXPORT) is exported.
  gnu_symbol_visibility : 'hidden',
  link_args : cc_version_script_arg ? ['-Wl,--version-script=' + meson.current_source_dir() / 'plugin.map'] : [],
  link_depends : files('plugin.map'),
  install : true,
  install_rpath : pose_plugin_rpath,
  install_dir : plugins_install_dir)
plugin_build_dir = meson.current_build_dir()
