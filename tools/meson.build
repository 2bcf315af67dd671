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
  install : true)
