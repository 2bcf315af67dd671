project('gst-pose', 'c', 'cpp',
  version : '0.1.0',
  license : 'LGPL-2.1-or-later',
  meson_version : '>= 1.0.0',
  default_options : [
    'cpp_std=c++17',
    'c_std=gnu11',
    'warning_level=2',
    'buildtype=debugoptimized',
  ])

gst_req = '>= 1.22'
gst_dep = dependency('gstreamer-1.0', version : gst_req)
gstbase_dep = dependency('gstreamer-base-1.0', version : gst_req)
gstvideo_dep = dependency('gstreamer-video-1.0', version : gst_req)
gstapp_dep = dependency('gstreamer-app-1.0', version : gst_req)
gstcheck_dep = dependency('gstreamer-check-1.0', version : gst_req, required : get_option('tests'))
opencv_dep = dependency('opencv4', version : '>= 4.5')
eigen_dep = dependency('eigen3', version : '>= 3.3')
jsonglib_dep = dependency('json-glib-1.0')
# The OpenVINO IR reader (lib/pose/net/openvino_ir.cpp) parses the .xml with libxml2.
libxml2_dep = dependency('libxml-2.0', version : '>= 2.9')
opencl_dep = dependency('OpenCL', required : false)
gtest_dep = dependency('gtest', main : true, required : get_option('tests'))
benchmark_dep = dependency('benchmark', required : get_option('benchmarks'))
thread_dep = dependency('threads')

pkg = import('pkgconfig')
gnome = import('gnome')

plugins_install_dir = get_option('libdir') / 'gstreamer-1.0'
pose_datadir = get_option('prefix') / get_option('datadir') / 'gst-pose'

# Where models are looked for, in order: $GST_POSE_MODEL_DIR, the source
# tree's models/ (filled by scripts/fetch-model.sh), the installed data dir
# (lib/pose/model_presets.cpp).
cdata = configuration_data()
cdata.set_quoted('GST_POSE_VERSION', meson.project_version())
cdata.set_quoted('GST_POSE_PACKAGE', 'gst-pose')
cdata.set_quoted('GST_POSE_ORIGIN', 'https://example.invalid/gst-pose')
cdata.set_quoted('GST_POSE_SOURCE_MODEL_DIR', meson.project_source_root() / 'models')
cdata.set_quoted('GST_POSE_INSTALLED_MODEL_DIR', pose_datadir / 'models')
cdata.set_quoted('GST_POSE_SHARED_DATA_DIR', meson.project_source_root() / '..' / 'shared' / 'data')
cdata.set_quoted('GST_POSE_SOURCE_ROOT', meson.project_source_root())
configure_file(output : 'gst_pose_config.h', configuration : cdata)
config_inc = include_directories('.')

add_project_arguments('-DGST_USE_UNSTABLE_API', language : ['c', 'cpp'])

subdir('lib')
subdir('gst')
subdir('tools')
if get_option('tests').allowed()
  subdir('tests')
endif
if get_option('examples').allowed()
  subdir('examples')
endif
