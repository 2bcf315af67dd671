# Element and metadata tests (GstCheck / GstHarness), one program per file.
# A test exits 77 (skipped) when it needs the model or ../shared/data and they
# are absent.
check_deps = [gstcheck_dep, gst_dep, gstbase_dep, gstvideo_dep, gstapp_dep, gstpose_dep,
              pose_core_dep, opencv_dep, jsonglib_dep]
foreach t : ['test_pose_meta_api', 'test_pose_json', 'test_posepaf', 'test_poseparse',
             'test_poseparse_device', 'test_posemeta', 'test_poseoverlay', 'test_pipeline',
             'test_launch_lines', 'test_rtsp', 'test_payloaders', 'test_posetrack',
             'test_openpose_export', 'test_hostile_input', 'test_state_cycles',
             'test_posepaf_instance', 'test_hand_face_meta', 'test_posehand_poseface',
             'test_poseimport']
  exe = executable(t, t + '.cpp',
    include_directories : [config_inc, test_common_inc],
    dependencies : check_deps + (t in ['test_rtsp', 'test_launch_lines'] ? [dependency('gstreamer-rtsp-server-1.0')] : []))
  # test_launch_lines runs every documented line (41): under the sanitizers it
  # would repeat what the element tests already cover there at many times their
  # cost, so .ci/run's sanitized pass leaves its suite out (README, "Run all tests").
  test(t, exe, env : test_env, timeout : 600, is_parallel : false,
       suite : t == 'test_launch_lines' ? ['launch-lines'] : [])
endforeach

# MQTT against a real mosquitto (started by the test; skipped without the
# mosquitto, mosquitto_passwd and openssl programs).
if mosquitto_dep.found()
  exe = executable('test_mqtt', 'test_mqtt.cpp',
    include_directories : [config_inc, test_common_inc],
    dependencies : check_deps + [mosquitto_dep])
  test('test_mqtt', exe, env : test_env, timeout : 300, is_parallel : false)
endif
