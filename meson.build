project('gst-pose', 'c', 'cpp',
  version : '0.1.0',
  license : 'LGPL-2.1-or-later',
  meson_version : '>= 1.0.0',
  default_options : [
    'cpp_std=c++17',
    'c_std=gnu11',
    'warning_level=2',
    'buildtype=debugoptimized',
    # prefix=${pcfiledir}/...: the installed .pc works wherever the prefix is
    # (a moved prefix, a DESTDIR stage), like the plugin's model lookup.
    'pkgconfig.relocatable=true',
  ])

gst_req = '>= 1.22'
gst_dep = dependency('gstreamer-1.0', version : gst_req)
gstbase_dep = dependency('gstreamer-base-1.0', version : gst_req)
gstvideo_dep = dependency('gstreamer-video-1.0', version : gst_req)
gstapp_dep = dependency('gstreamer-app-1.0', version : gst_req)
gstcheck_dep = dependency('gstreamer-check-1.0', version : gst_req, required : get_option('tests'))
opencv_dep = dependency('opencv4', version : '>= 4.5')
# Eigen: the tracker's Kalman filter (lib/pose/track/motion.*); core-only, not
# in the installed pkg-config file.
eigen_dep = dependency('eigen3', version : '>= 3.3')
jsonglib_dep = dependency('json-glib-1.0')
# The OpenVINO IR reader (lib/pose/net/openvino_ir.cpp) parses the .xml with libxml2.
libxml2_dep = dependency('libxml-2.0', version : '>= 2.9')
opencl_dep = dependency('OpenCL', required : false)
gtest_dep = dependency('gtest', main : true, required : get_option('tests'))
benchmark_dep = dependency('benchmark', required : get_option('benchmarks'))
thread_dep = dependency('threads')

# GNU ld / lld version scripts: the libraries export only their C entry points
# (lib/gst/pose/libgstpose.map, gst/plugin.map).
cc_version_script_arg = meson.get_compiler('cpp').has_link_argument(
  '-Wl,--version-script=' + meson.project_source_root() / 'lib' / 'gst' / 'pose' / 'libgstpose.map')

pkg = import('pkgconfig')
gnome = import('gnome')

plugins_install_dir = get_option('libdir') / 'gstreamer-1.0'
pose_datadir = get_option('prefix') / get_option('datadir') / 'gst-pose'

# Where models are looked for, in order (lib/pose/net/model_presets.cpp): the
# folders of $GST_POSE_MODEL_DIR, the installed models folder next to the
# plugin (found from the plugin's own file name, so a prefix moved elsewhere or
# staged with DESTDIR works), the configured <prefix>/share/gst-pose/models.
# The source tree's models/ is never compiled into what is installed: meson
# test and meson devenv put it in GST_POSE_MODEL_DIR.
pose_models_subdir = get_option('datadir') / 'gst-pose' / 'models'
plugin_to_models = ''  # relative path from the plugin's folder; '' if not relative
if not plugins_install_dir.startswith('/') and not pose_models_subdir.startswith('/')
  up = []
  foreach part : plugins_install_dir.split('/')
    up += '..'
  endforeach
  plugin_to_models = '/'.join(up) / pose_models_subdir
endif
# RUNPATH of what is installed, so that a prefix outside the dynamic linker's
# path (e.g. $HOME/.local) loads without LD_LIBRARY_PATH: the plugin and the
# tools find libgstpose-1.0 in <libdir> relative to their own place ($ORIGIN),
# so a moved or DESTDIR-staged prefix works too (tests/install checks it).
# None for prefix /usr, where the linker looks anyway (distribution packages).
pose_plugin_rpath = ''
pose_bin_rpath = ''
if get_option('prefix') != '/usr'
  if get_option('libdir').startswith('/') or get_option('bindir').startswith('/')
    pose_plugin_rpath = get_option('prefix') / get_option('libdir')
    pose_bin_rpath = pose_plugin_rpath
  else
    pose_plugin_rpath = '$ORIGIN/..'  # <libdir>/gstreamer-1.0 -> <libdir>
    bin_to_root = []
    foreach part : get_option('bindir').split('/')
      bin_to_root += '..'
    endforeach
    pose_bin_rpath = '$ORIGIN' / '/'.join(bin_to_root) / get_option('libdir')
  endif
endif
cdata = configuration_data()
cdata.set_quoted('GST_POSE_VERSION', meson.project_version())
cdata.set_quoted('GST_POSE_PACKAGE', 'gst-pose')
# The plugin's origin (gst-inspect's "Origin URL"): the project has no public
# home yet, so the default is GStreamer's own placeholder; packagers set theirs
# with -Dpackage-origin=URL.
cdata.set_quoted('GST_POSE_ORIGIN', get_option('package-origin'))
cdata.set_quoted('GST_POSE_INSTALLED_MODEL_DIR', pose_datadir / 'models')
cdata.set_quoted('GST_POSE_PLUGIN_SUBDIR', plugins_install_dir)
cdata.set_quoted('GST_POSE_PLUGIN_TO_MODELS', plugin_to_models)
# Source-tree paths, for the test and benchmark programs only (never installed;
# tests/install checks that no installed file contains the source path).
cdata.set_quoted('GST_POSE_SOURCE_MODEL_DIR', meson.project_source_root() / 'models')
cdata.set_quoted('GST_POSE_SHARED_DATA_DIR', meson.project_source_root() / '..' / 'shared' / 'data')
cdata.set_quoted('GST_POSE_SOURCE_ROOT', meson.project_source_root())
configure_file(output : 'gst_pose_config.h', configuration : cdata)
config_inc = include_directories('.')

add_project_arguments('-DGST_USE_UNSTABLE_API', language : ['c', 'cpp'])

# meson devenv -C build: the build tree's plugin, library, typelib and the
# source tree's models, as the tests see them.
devenv = environment()
devenv.prepend('GST_PLUGIN_PATH', meson.project_build_root() / 'gst')
devenv.prepend('GI_TYPELIB_PATH', meson.project_build_root() / 'lib' / 'gst' / 'pose')
devenv.append('GST_POSE_MODEL_DIR', meson.project_source_root() / 'models', separator : ':')
meson.add_devenv(devenv)

subdir('lib')
subdir('gst')
subdir('tools')
if get_option('tests').allowed()
  subdir('tests')
endif
if get_option('examples').allowed()
  subdir('examples')
endif
