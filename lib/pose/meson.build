# Each algorithm step in its own file.
pose_core_sources = []
foreach name : ['models', 'geometry', 'peaks', 'limbs', 'association', 'parse',
                'tf_graph_patch', 'net_runner', 'preprocess', 'multiscale',
                'tflite_import', 'render', 'opencl_postprocess', 'model_presets',
                'json_scan']
  pose_core_sources += files(name + '.cpp')
endforeach
# The network graph shared by the importers and the engines (lib/pose/net/).
pose_core_sources += files('net/graph.cpp')

# OpenCL post-processing (opencl_postprocess.cpp, kernels/*.cl): the kernels are
# embedded into a generated header; without OpenCL the same API is built as a
# stub that reports why it is unavailable.
pose_core_extra_deps = []
pose_core_cpp_args = []
pose_have_opencl = false
if get_option('opencl').allowed() and opencl_dep.found()
  pose_cl_kernels = files('kernels/common.cl', 'kernels/peaks.cl', 'kernels/limbs.cl')
  pose_core_sources += custom_target('pose-opencl-kernels',
    input : pose_cl_kernels,
    output : 'opencl_kernels.h',
    depend_files : files('embed_cl.py'),
    command : [find_program('python3'), files('embed_cl.py'), '@OUTPUT@', '@INPUT@'])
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

# TensorFlow Lite import (tflite_import.cpp): flatc compiles our subset of
# TensorFlow Lite's schema into a header-only reader/builder (the tests build
# small models with it too, through pose_tflite_schema_h).
pose_flatbuffers_dep = dependency('flatbuffers').partial_dependency(compile_args : true, includes : true)
pose_tflite_schema_h = custom_target('pose-tflite-schema',
  input : 'tflite_schema.fbs',
  output : 'tflite_schema_generated.h',
  command : [find_program('flatc'), '--cpp', '-o', '@OUTDIR@', '@INPUT@'])
pose_core_sources += pose_tflite_schema_h
pose_core_extra_deps += pose_flatbuffers_dep

pose_core_inc = include_directories('..')
pose_core_lib = static_library('pose-core', pose_core_sources,
  include_directories : [pose_core_inc, config_inc],
  dependencies : [opencv_dep, eigen_dep, thread_dep] + pose_core_extra_deps,
  cpp_args : pose_core_cpp_args,
  pic : true)
pose_core_dep = declare_dependency(link_with : pose_core_lib,
  include_directories : pose_core_inc,
  dependencies : [opencv_dep, eigen_dep] + pose_core_extra_deps)
