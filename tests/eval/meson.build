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
