test('test_install', find_program('bash'),
  args : [files('test_install.sh'), meson.project_build_root(), meson.project_source_root(),
          get_option('prefix'), get_option('libdir'), get_option('bindir'), plugins_install_dir,
          gst_system_plugins, is_variable('gstpose_gir') ? 'gir' : 'no-gir'],
  timeout : 120,
  is_parallel : false)
