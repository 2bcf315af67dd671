# Google Benchmark programs. bench_parse: the core post-processing against
# the number of people (see docs/PERFORMANCE.md for the command and figures).
bench_parse_exe = executable('bench_parse', 'bench_parse.cpp',
  include_directories : [config_inc, test_common_inc],
  dependencies : [pose_field_renderer_dep, benchmark_dep])
benchmark('bench_parse', bench_parse_exe, env : test_env, timeout : 300)
