# tools/: gst-pose-eval, the COCO keypoint evaluation tool (docs/ACCURACY.md).
#
# The metric (pycocotools' COCOeval for keypoints) is a small C++ library that
# the tool and tests/eval link; it needs json-glib only.
pose_eval_lib = static_library('pose-eval',
  files('coco_eval.cpp', 'coco_mapping.cpp'),
  include_directories : [config_inc],
  dependencies : [jsonglib_dep, pose_core_dep])
pose_eval_dep = declare_dependency(link_with : pose_eval_lib,
  include_directories : include_directories('.'),
  dependencies : [pose_core_dep])

gst_pose_eval_exe = executable('gst-pose-eval', 'gst_pose_eval.cpp',
  include_directories : [config_inc],
  dependencies : [pose_eval_dep, gst_dep, gstapp_dep, gstvideo_dep, gstpose_dep, jsonglib_dep],
  install_rpath : pose_bin_rpath,
  install : true)

# gst-pose-fetch-model: scripts/fetch-model.sh with the installed catalogue and
# models folder (<datadir>/gst-pose/models, where the installed plugin looks).
# The wrapper finds them relative to its own place (BIN_TO_PKGDATADIR).
bin_up = []
foreach part : get_option('bindir').split('/')
  bin_up += '..'
endforeach
pose_pkgdatadir_rel = get_option('datadir') / 'gst-pose'
fetch_conf = configuration_data()
fetch_conf.set('BIN_TO_PKGDATADIR', get_option('bindir').startswith('/') or pose_pkgdatadir_rel.startswith('/')
               ? pose_datadir : '/'.join(bin_up) / pose_pkgdatadir_rel)
configure_file(input : 'gst-pose-fetch-model.in', output : 'gst-pose-fetch-model',
  configuration : fetch_conf,
  install : true, install_dir : get_option('bindir'), install_mode : 'rwxr-xr-x')
install_data(files('../scripts/fetch-model.sh', '../scripts/model-catalogue.txt'),
  install_dir : get_option('datadir') / 'gst-pose')
install_emptydir(get_option('datadir') / 'gst-pose' / 'models')
install_data(files('../COPYING', '../MODELS-LICENCES.md'),
  install_dir : get_option('datadir') / 'doc' / 'gst-pose')

# gst-pose-run: many cameras in one process (docs/USAGE.md, Cameras). Its
# logic is lib/pose/run/; /metrics is served with libsoup 3, the re-stream with
# gst-rtsp-server, the state published with libmosquitto.
soup_dep = dependency('libsoup-3.0', required : false)
rtsp_server_tool_dep = dependency('gstreamer-rtsp-server-1.0', required : false)
if soup_dep.found() and rtsp_server_tool_dep.found() and mosquitto_dep.found()
  gst_pose_run_exe = executable('gst-pose-run', 'gst_pose_run.cpp',
    dependencies : [pose_run_dep, pose_core_dep, gst_dep, gstpose_dep, soup_dep,
                    rtsp_server_tool_dep] + pose_mqtt_deps,
    install_rpath : pose_bin_rpath,
    install : true)
else
  message('gst-pose-run: not built (needs libsoup-3.0-dev, libgstrtspserver-1.0-dev, libmosquitto-dev)')
endif
