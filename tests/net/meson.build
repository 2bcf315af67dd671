# posepaf's core: graph patch, preprocessing, multi-scale merge, model loading
# (tiny generated Caffe/ONNX nets), the Graph -> OpenCV DNN builder
# (test_opencv_graph: tiny graphs against hand-computed outputs), and tests with
# the real model on the shared images (exit 77 when the model or ../shared/data is absent).
gtest_nomain_dep = dependency('gtest', main : false, required : get_option('tests'))
foreach t : ['test_net_core', 'test_net_model', 'test_opencv_graph', 'test_openvino_ir',
             'test_openvino_model']
  exe = executable(t, t + '.cpp',
    include_directories : [config_inc, test_common_inc],
    dependencies : [gtest_nomain_dep, pose_core_dep])
  test(t, exe, env : test_env, suite : 'net', timeout : 300)
endforeach

# The oneDNN engine op by op against the plain-loop reference (graph_reference.h).
test_onednn_engine = executable('test_onednn_engine', 'test_onednn_engine.cpp',
  include_directories : [config_inc, test_common_inc],
  dependencies : [gtest_nomain_dep, pose_core_dep])
test('test_onednn_engine', test_onednn_engine, env : test_env, suite : 'net', timeout : 120)
# ... and on every shipped model against OpenCV DNN on a real frame.
test_onednn_models = executable('test_onednn_models', 'test_onednn_models.cpp',
  include_directories : [config_inc, test_common_inc],
  dependencies : [gtest_nomain_dep, pose_core_dep])
test('test_onednn_models', test_onednn_models, env : test_env, suite : 'net', timeout : 300)
# ... and INT8 on the INT8 Lightweight OpenPose IR against the emulated quantisation.
test_onednn_int8_model = executable('test_onednn_int8_model', 'test_onednn_int8_model.cpp',
  include_directories : [config_inc, test_common_inc],
  dependencies : [gtest_nomain_dep, pose_core_dep])
test('test_onednn_int8_model', test_onednn_int8_model, env : test_env, suite : 'net', timeout : 300)
# Frames through several runners at once (posepaf's parallel-frames).
test_inference_pool = executable('test_inference_pool', 'test_inference_pool.cpp',
  include_directories : [config_inc, test_common_inc],
  dependencies : [gtest_dep, pose_core_dep, dependency('glib-2.0')])
test('test_inference_pool', test_inference_pool, env : test_env, suite : 'net', timeout : 300)

if benchmark_dep.found()
  # The TF.js landmark models' bare forward on each engine (docs/TFJS.md).
  bench_tfjs = executable('bench_tfjs', 'bench_tfjs.cpp',
    include_directories : [config_inc, test_common_inc],
    dependencies : [benchmark_dep, pose_core_dep])
  bench_net = executable('bench_net', 'bench_net.cpp',
    include_directories : [config_inc, test_common_inc],
    dependencies : [benchmark_dep, pose_core_dep, gstpose_dep, gst_dep, gstvideo_dep, gstapp_dep])
endif

# The graph importers (lib/pose/net/): each shipped model's Graph against
# today's loader on a real frame (skipped without the models or shared data),
# and small generated TFLite / GraphDef files for each operator and error.
test_graph_import = executable('test_graph_import', 'test_graph_import.cpp',
  include_directories : [config_inc, test_common_inc],
  dependencies : [gtest_dep, pose_core_dep])
test('test_graph_import', test_graph_import, env : test_env, suite : 'net', timeout : 300)
test_graph_import_ops = executable('test_graph_import_ops', 'test_graph_import_ops.cpp',
  pose_tflite_schema_h,
  include_directories : [config_inc, test_common_inc, include_directories('../tflite')],
  dependencies : [gtest_dep, pose_core_dep])
test('test_graph_import_ops', test_graph_import_ops, env : test_env, suite : 'net', timeout : 120)

# The TensorFlow.js graph-model importer: generated models (weight encodings,
# ops, hostile files) and the MediaPipe models against TensorFlow.js's outputs
# (data/tfjs-reference.json, written by tests/tfjs-reference/run-reference.js).
test_tfjs_import = executable('test_tfjs_import', 'test_tfjs_import.cpp',
  include_directories : [config_inc, test_common_inc],
  cpp_args : ['-DPOSE_TEST_SOURCE_DIR="' + meson.current_source_dir() + '"'],
  dependencies : [gtest_dep, pose_core_dep, jsonglib_dep])
test('test_tfjs_import', test_tfjs_import, env : test_env, suite : 'net', timeout : 300)

# The oneDNN engine's fusion plan, INT8 algebra and hand kernels, without a
# network (lib/pose/net/onednn_fusion.h, onednn_int8.h, onednn_kernels.h).
# (The kernels' cases only where oneDNN is built: pose_onednn_args.)
test_onednn_fusion = executable('test_onednn_fusion', 'test_onednn_fusion.cpp',
  include_directories : [config_inc, test_common_inc],
  cpp_args : pose_onednn_args,
  dependencies : [gtest_dep, pose_core_dep])
test('test_onednn_fusion', test_onednn_fusion, env : test_env, suite : 'net', timeout : 60)

# Not a test: the oneDNN engine's outputs as fingerprints, to diff two builds
# before and after a refactor that must not change a bit (see its header).
onednn_fingerprint = executable('onednn_fingerprint', 'onednn_fingerprint.cpp',
  include_directories : [config_inc, test_common_inc],
  dependencies : [pose_core_dep])
