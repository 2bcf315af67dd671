# Element and metadata tests (GstCheck / GstHarness), one program per file.
# A test exits 77 (skipped) when it needs the model or ../shared/data and they
# are absent.
check_deps = [gstcheck_dep, gst_dep, gstbase_dep, gstvideo_dep, gstapp_dep, gstpose_dep,
              pose_core_dep, opencv_dep, jsonglib_dep]
foreach t : ['test_pose_meta_api', 'test_pose_json', 'test_posepaf', 'test_poseparse',
             'test_poseparse_device', 'test_posemeta', 'test_poseoverlay', 'test_pipeline',
             'test_launch_lines', 'test_rtsp', 'test_hostile_input', 'test_state_cycles']
  exe = executable(t, t + '.cpp',
    include_directories : [config_inc, test_common_inc],
    dependencies : check_deps + (t == 'test_rtsp' ? [dependency('gstreamer-rtsp-server-1.0')] : []))
  test(t, exe, env : test_env, timeout : 600, is_parallel : false)
endforeach
