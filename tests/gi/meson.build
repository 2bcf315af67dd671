# Python through GObject introspection: reads GstPoseMeta with the GstPose
# typelib built here. Uses the system python (/usr/bin/python3, which has gi),
# not whatever python is first on PATH. Skips (77) without gi or the typelib.
gi_python = find_program('/usr/bin/python3', required : false)
if gi_python.found() and is_variable('gstpose_gir')
  gi_env = environment()
  gi_env.set('GST_PLUGIN_PATH_1_0', plugin_build_dir)
  gi_env.set('GST_PLUGIN_SYSTEM_PATH_1_0', gst_system_plugins)
  gi_env.set('GST_REGISTRY_1_0', meson.current_build_dir() / 'registry.bin')
  gi_env.set('GST_REGISTRY_FORK', 'no')
  gi_env.set('GST_DEBUG', '*:2')
  gi_env.set('GST_POSE_SOURCE_ROOT', meson.project_source_root())
  gi_env.set('OPENCV_LOG_LEVEL', 'ERROR')
  gi_env.append('GST_POSE_MODEL_DIR', meson.project_source_root() / 'models', separator : ':')
  gi_env.prepend('GI_TYPELIB_PATH', meson.project_build_root() / 'lib' / 'gst' / 'pose')
  gi_env.prepend('LD_LIBRARY_PATH', meson.project_build_root() / 'lib' / 'gst' / 'pose')
  test('test_pose_gi', gi_python,
    args : [files('test_pose_gi.py')],
    depends : [gstpose_gir, gstpose_plugin],
    env : gi_env,
    timeout : 120,
    is_parallel : false)
endif
