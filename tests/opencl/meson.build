# OpenCL post-processing against the CPU reference (exit 77 without an OpenCL
# device), and the CPU-vs-OpenCL benchmark. Needs tests/lib's field renderer.
opencl_gtest_dep = dependency('gtest', main : false, required : get_option('tests'))
opencl_test_deps = [opencl_gtest_dep, pose_core_dep, pose_field_renderer_dep]

foreach t : ['test_opencl_postprocess', 'test_opencl_model']
  if opencl_gtest_dep.found()
    exe = executable(t, t + '.cpp',
      include_directories : [config_inc, test_common_inc],
      dependencies : opencl_test_deps)
    test(t, exe, env : test_env, suite : 'opencl', timeout : 300)
  endif
endforeach

if benchmark_dep.found()
  bench_opencl = executable('bench_opencl', 'bench_opencl.cpp',
    include_directories : [config_inc, test_common_inc],
    dependencies : [benchmark_dep] + opencl_test_deps)
endif
