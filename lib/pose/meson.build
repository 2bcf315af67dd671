# Each algorithm step in its own file. (The list is filtered by existence only
# while the tree is being built up.)
pose_core_sources = []
foreach name : ['models', 'geometry', 'peaks', 'limbs', 'association', 'parse',
                'tf_graph_patch', 'net_runner', 'preprocess', 'multiscale',
                'tflite_import', 'render', 'opencl_postprocess']
  if fs.exists(name + '.cpp')
    pose_core_sources += files(name + '.cpp')
  endif
endforeach

pose_core_inc = include_directories('..')
pose_core_lib = static_library('pose-core', pose_core_sources,
  include_directories : [pose_core_inc, config_inc],
  dependencies : [opencv_dep, eigen_dep, thread_dep],
  pic : true)
pose_core_dep = declare_dependency(link_with : pose_core_lib,
  include_directories : pose_core_inc,
  dependencies : [opencv_dep, eigen_dep])
