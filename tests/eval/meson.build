# tests/eval: the COCO keypoint metric on hand-made cases, and gst-pose-eval on
# the shared COCO val2017 images with the real model (skips without them).
test_coco_eval = executable('test_coco_eval', 'test_coco_eval.cpp',
  include_directories : [config_inc, test_common_inc],
  dependencies : [pose_eval_dep, gtest_dep])
test('test_coco_eval', test_coco_eval, env : test_env, timeout : 60)

test_gst_pose_eval = executable('test_gst_pose_eval', 'test_gst_pose_eval.cpp',
  include_directories : [config_inc, test_common_inc],
  dependencies : [pose_eval_dep, dependency('gtest', main : false), jsonglib_dep])
test('test_gst_pose_eval', test_gst_pose_eval,
  args : [gst_pose_eval_exe.full_path()],
  depends : [gst_pose_eval_exe, gstpose_plugin],
  env : test_env, timeout : 600, is_parallel : false)

# The metric against an independent implementation (coco_keypoints_reference.py)
# on seeded random data sets and, when present, the shared annotation files.
coco_eval_stats = executable('coco-eval-stats', 'coco_eval_stats.cpp',
  include_directories : [config_inc],
  dependencies : [pose_eval_dep])
cross_check_python = find_program('/usr/bin/python3', 'python3')
test('test_coco_cross_check', cross_check_python,
  args : [files('test_coco_cross_check.py'), coco_eval_stats.full_path(),
          meson.project_source_root() / '..' / 'shared' / 'data' / 'eval'],
  depends : [coco_eval_stats],
  timeout : 300)
