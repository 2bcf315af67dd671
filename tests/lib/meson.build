# Core library tests (GoogleTest, no GStreamer): each algorithm step on
# hand-checked inputs, and parse() end to end on the paper's ground-truth
# fields drawn by field_renderer.
pose_field_renderer = static_library('pose-field-renderer', 'field_renderer.cpp', 'track_scenes.cpp',
  dependencies : [pose_core_dep])
pose_field_renderer_dep = declare_dependency(link_with : pose_field_renderer,
  include_directories : include_directories('.'),
  dependencies : [pose_core_dep])

foreach t : ['test_models', 'test_geometry', 'test_peaks', 'test_limbs',
             'test_association', 'test_parse', 'test_track', 'test_shared_instance']
  exe = executable(t, t + '.cpp',
    dependencies : [pose_field_renderer_dep, gtest_dep])
  test(t, exe, env : test_env, suite : 'core')
endforeach

# parse() on the real network output (needs the default model and the shared
# images; exits 77 otherwise).
exe = executable('test_parse_model', 'test_parse_model.cpp',
  include_directories : [config_inc, test_common_inc],
  dependencies : [pose_core_dep, dependency('gtest', main : false)])
test('test_parse_model', exe, env : test_env, suite : 'core', timeout : 300)

# pose::mqtt without a broker (test_mqtt in tests/check runs a real one).
if mosquitto_dep.found()
  exe = executable('test_mqtt_publisher', 'test_mqtt_publisher.cpp',
    dependencies : pose_mqtt_deps + [gtest_dep])
  test('test_mqtt_publisher', exe, env : test_env, suite : 'core', timeout : 60)
endif

# gst-pose-run's configuration checks, backoff and metrics (lib/pose/run/).
exe = executable('test_run_core', 'test_run_core.cpp',
  dependencies : [pose_run_dep, gtest_dep])
test('test_run_core', exe, env : test_env, suite : 'core')
