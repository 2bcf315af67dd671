# TensorFlow Lite import tests: small flatbuffers built with the generated
# builder (pose_tflite_schema_h from lib/pose), failure cases, and the shared
# PINTO models on tfpose-p3.jpg (skipped when ../shared/data is absent).
test_tflite_import = executable('test_tflite_import',
  'test_tflite_import.cpp', pose_tflite_schema_h,
  include_directories : [config_inc, test_common_inc],
  dependencies : [pose_core_dep, gtest_dep, opencv_dep])
test('test_tflite_import', test_tflite_import, env : test_env, timeout : 600)

# Forward time per shared model (docs/TFLITE.md): a benchmark, not a test.
if benchmark_dep.found()
  executable('bench_tflite', 'bench_tflite.cpp',
    include_directories : [config_inc, test_common_inc],
    dependencies : [pose_core_dep, benchmark_dep, opencv_dep])
endif
