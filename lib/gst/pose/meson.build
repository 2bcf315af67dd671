# libgstpose-1.0: what applications link against (GstPoseMeta, the tensor meta,
# the JSON form). C API, implemented in C++.
gstpose_headers = files('pose_prelude.h')
gstpose_sources = []
foreach name : ['pose_types', 'pose_tensor_meta', 'pose_meta', 'pose_json']
  gstpose_headers += files(name + '.h')
  gstpose_sources += files(name + '.cpp')
endforeach

gstpose_inc = include_directories('../..')
# Hidden visibility: only the GST_POSE_API functions of the headers are
# exported (pose_prelude.h); the C++ core linked in stays private.
gstpose_lib = library('gstpose-1.0', gstpose_sources,
  include_directories : [gstpose_inc, config_inc],
  dependencies : [gst_dep, gstvideo_dep, jsonglib_dep, pose_core_dep],
  cpp_args : ['-DBUILDING_GST_POSE'],
  gnu_symbol_visibility : 'hidden',
  link_args : cc_version_script_arg ? ['-Wl,--version-script=' + meson.current_source_dir() / 'libgstpose.map'] : [],
  link_depends : files('libgstpose.map'),
  version : '0.1.0',
  soversion : '0',
  install : true)
install_headers(gstpose_headers, subdir : 'gstreamer-1.0/gst/pose')

gstpose_dep = declare_dependency(link_with : gstpose_lib,
  include_directories : gstpose_inc,
  dependencies : [gst_dep, gstvideo_dep, jsonglib_dep])

# Requires: what the installed headers include (gst/gst.h). The library's own
# dependencies (GstVideo, json-glib, the core's OpenCV, flatbuffers, OpenCL)
# are not needed to compile or link against it: no Requires.private, so
# pkg-config works without their -dev packages (no static library is installed).
pkg.generate(
  name : 'gstreamer-pose-1.0',
  description : 'gst-pose: multi-person 2D pose metadata for GStreamer',
  libraries : ['-L${libdir}', '-lgstpose-1.0'],
  subdirs : 'gstreamer-1.0',
  requires : ['gstreamer-1.0 ' + gst_req],
  filebase : 'gstreamer-pose-1.0')
meson.override_dependency('gstreamer-pose-1.0', gstpose_dep)

gir_scanner = find_program('g-ir-scanner', required : get_option('introspection'))
if gir_scanner.found() and not get_option('introspection').disabled()
  gstpose_gir = gnome.generate_gir(gstpose_lib,
    sources : gstpose_headers,
    namespace : 'GstPose',
    nsversion : '1.0',
    identifier_prefix : 'GstPose',
    symbol_prefix : ['gst_pose', 'gst_buffer'],
    includes : ['Gst-1.0', 'GstVideo-1.0'],
    header : 'gst/pose/pose_meta.h',
    export_packages : 'gstreamer-pose-1.0',
    install : true,
    # The scanner calls every *_get_type(); the meta API types need
    # GStreamer's quarks, so initialise it first (as GStreamer's own GIRs do).
    extra_args : ['--c-include=gst/pose/pose_meta.h',
                  '--add-init-section=extern void gst_init(gint*,gchar**);' +
                  'g_setenv("GST_REGISTRY_1.0", "/no/way/this/exists.reg", TRUE);' +
                  'g_setenv("GST_PLUGIN_PATH_1_0", "", TRUE);' +
                  'g_setenv("GST_PLUGIN_SYSTEM_PATH_1_0", "", TRUE);' +
                  'gst_init(NULL,NULL);'])
endif
