# lib/pose is in rooms, one folder a layer (docs/ARCHITECTURE.md, "Rooms"):
# the top folder holds the skeleton tables and geometry that every room uses;
# io/ reads and writes files and brokers; parse/ turns maps into people; net/
# turns a model file into an engine and runs it; track/, landmarks/, render/
# and run/ build on those. tests/check/test_layering.py keeps the includes
# running down only.
pose_core_sources = files('models.cpp', 'geometry.cpp')
pose_core_sources += files('io/json_scan.cpp', 'io/regular_file.cpp')
pose_core_sources += files('parse/peaks.cpp', 'parse/limbs.cpp', 'parse/association.cpp',
                            'parse/parse.cpp', 'parse/opencl_postprocess.cpp')
pose_core_sources += files('render/render.cpp')
# The network layer (lib/pose/net/): readers into one Graph, the engines, the
# runner, its pool and the shared instances, presets and preprocessing.
pose_core_sources += files('net/net_runner.cpp', 'net/tf_graph_patch.cpp', 'net/preprocess.cpp',
                            'net/multiscale.cpp', 'net/tflite_reader.cpp',
                            'net/model_presets.cpp', 'net/inference_pool.cpp',
                            'net/shared_instance.cpp')
pose_core_sources += files('net/graph.cpp', 'net/opencv_graph.cpp', 'net/openvino_ir.cpp',
                             'net/tflite_graph.cpp', 'net/tf_graph.cpp', 'net/tfjs_graph.cpp',
                             'net/import.cpp', 'net/engine.cpp')
# Tracking (lib/pose/track/): the tracker, its motion model and smoothing.
pose_core_sources += files('track/tracker.cpp', 'track/motion.cpp', 'track/one_euro.cpp',
                            'track/optical_flow.cpp', 'track/appearance.cpp')
# Hands and faces (lib/pose/landmarks/): crops from the body keypoints, the
# landmark networks, the face layout.
pose_core_sources += files('landmarks/crops.cpp', 'landmarks/face_layout.cpp',
                            'landmarks/landmark_net.cpp')

# OpenCL post-processing (opencl_postprocess.cpp, kernels/*.cl): the kernels are
# embedded into a generated header; without OpenCL the same API is built as a
# stub that reports why it is unavailable.
pose_core_extra_deps = []
pose_core_cpp_args = []
pose_have_opencl = false
if get_option('opencl').allowed() and opencl_dep.found()
  pose_cl_kernels = files('parse/kernels/common.cl', 'parse/kernels/peaks.cl', 'parse/kernels/limbs.cl')
  pose_core_sources += custom_target('pose-opencl-kernels',
    input : pose_cl_kernels,
    output : 'opencl_kernels.h',
    depend_files : files('parse/embed_cl.py'),
    command : [find_program('python3'), files('parse/embed_cl.py'), '@OUTPUT@', '@INPUT@'])
  pose_core_extra_deps += opencl_dep
  pose_core_cpp_args += '-DPOSE_HAVE_OPENCL=1'
  pose_have_opencl = true
elif get_option('opencl').enabled()
  error('-Dopencl=enabled but no OpenCL found: install ocl-icd-opencl-dev and opencl-headers (and pocl-opencl-icd for a CPU device)')
endif
if pose_have_opencl
  message('OpenCL post-processing: built')
elif opencl_dep.found()
  message('OpenCL post-processing: not built (-Dopencl=disabled)')
else
  message('OpenCL post-processing: not built (no OpenCL headers/loader found)')
endif

# TensorFlow Lite import (net/tflite_reader.cpp, net/tflite_graph.cpp): flatc compiles our subset of
# TensorFlow Lite's schema into a header-only reader/builder (the tests build
# small models with it too, through pose_tflite_schema_h).
pose_flatbuffers_dep = dependency('flatbuffers').partial_dependency(compile_args : true, includes : true)
pose_tflite_schema_h = custom_target('pose-tflite-schema',
  input : 'net/tflite_schema.fbs',
  output : 'tflite_schema_generated.h',
  command : [find_program('flatc'), '--cpp', '-o', '@OUTDIR@', '@INPUT@'])
pose_core_sources += pose_tflite_schema_h
pose_core_extra_deps += pose_flatbuffers_dep

# oneDNN engine (net/onednn_*.cpp, the only files that include dnnl.hpp):
# optional; without it the same API is built and reports that it is absent, and
# posepaf runs every model on OpenCV DNN. Debian's libdnnl-dev ships a CMake
# package (no pkg-config file) and uses the OpenMP runtime; the engine sets
# the OpenMP thread count of the calling thread (threads property), so it needs
# OpenMP itself.
dnnl_dep = dependency('dnnl', method : 'cmake', modules : ['DNNL::dnnl'],
                      required : get_option('onednn'))
openmp_dep = dependency('openmp', required : get_option('onednn'))
pose_have_onednn = dnnl_dep.found() and openmp_dep.found() and get_option('onednn').allowed()
pose_onednn_args = pose_have_onednn ? ['-DPOSE_HAVE_ONEDNN=1'] : []
pose_onednn_lib = static_library('pose-onednn',
  files('net/onednn_engine.cpp', 'net/onednn_fusion.cpp', 'net/onednn_int8.cpp',
        'net/onednn_kernels.cpp', 'net/onednn_builders.cpp'),
  include_directories : [include_directories('..'), config_inc],
  dependencies : pose_have_onednn ? [dnnl_dep, openmp_dep] : [],
  cpp_args : pose_onednn_args,
  gnu_symbol_visibility : 'hidden',
  pic : true)
message(pose_have_onednn ? 'oneDNN engine: built' : 'oneDNN engine: not built (no libdnnl-dev or -Donednn=disabled)')
pose_core_cpp_args += pose_onednn_args
if pose_have_onednn
  pose_core_extra_deps += [dnnl_dep.partial_dependency(links : true), openmp_dep]
endif

# The model catalogue's sha256 sums (scripts/model-catalogue.txt), checked when
# a catalogued file loads (model_presets.cpp), with OpenSSL's libcrypto.
pose_core_sources += custom_target('pose-model-catalogue',
  input : files('../../scripts/model-catalogue.txt'),
  output : 'model_catalogue.h',
  depend_files : files('net/embed_catalogue.py'),
  command : [find_program('python3'), files('net/embed_catalogue.py'), '@OUTPUT@', '@INPUT@'])
libcrypto_dep = dependency('libcrypto')
pose_core_extra_deps += libcrypto_dep

pose_core_inc = include_directories('..')
pose_core_lib = static_library('pose-core', pose_core_sources,
  include_directories : [pose_core_inc, config_inc],
  dependencies : [opencv_dep, eigen_dep, thread_dep, libxml2_dep, jsonglib_dep] + pose_core_extra_deps,
  cpp_args : pose_core_cpp_args,
  link_with : pose_onednn_lib,
  # Linked statically into libgstpose-1.0, the plugin and the tools: hidden, so
  # no shared object exports a pose:: symbol.
  gnu_symbol_visibility : 'hidden',
  pic : true)
pose_core_dep = declare_dependency(link_with : [pose_core_lib, pose_onednn_lib],
  include_directories : pose_core_inc,
  dependencies : [opencv_dep, eigen_dep, libxml2_dep, jsonglib_dep] + pose_core_extra_deps)

# MQTT publishing (mqtt_publisher.cpp) over libmosquitto, optional: without it
# posemeta reports an mqtt:// location as an error at start-up.
mosquitto_dep = dependency('libmosquitto', required : false)
pose_mqtt_deps = []
if mosquitto_dep.found()
  pose_mqtt_lib = static_library('pose-mqtt', files('io/mqtt_publisher.cpp'),
    include_directories : [pose_core_inc],
    dependencies : [mosquitto_dep, thread_dep, dependency('openssl'), pose_core_dep],
    gnu_symbol_visibility : 'hidden',
    pic : true)
  pose_mqtt_deps = [declare_dependency(link_with : pose_mqtt_lib,
    include_directories : pose_core_inc,
    compile_args : ['-DGST_POSE_HAVE_MQTT=1'],
    dependencies : [mosquitto_dep, thread_dep, dependency('openssl'), pose_core_dep])]
  message('MQTT publishing: built (libmosquitto ' + mosquitto_dep.version() + ')')
else
  message('MQTT publishing: not built (no libmosquitto; install libmosquitto-dev)')
endif

# gst-pose-run's logic (lib/pose/run/): camera configuration and its checks,
# reconnection backoff, per-camera health with its Prometheus and table forms.
# No GStreamer or GLib types: tools/gst_pose_run.cpp is the glue.
pose_run_lib = static_library('pose-run',
  files('run/camera_config.cpp', 'run/backoff.cpp', 'run/metrics.cpp'),
  include_directories : [pose_core_inc],
  gnu_symbol_visibility : 'hidden',
  pic : true)
pose_run_dep = declare_dependency(link_with : pose_run_lib, include_directories : pose_core_inc)
