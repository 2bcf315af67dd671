# Google Benchmark programs. bench_parse: the core post-processing against
# the number of people (see docs/PERFORMANCE.md for the command and figures).
bench_parse_exe = executable('bench_parse', 'bench_parse.cpp',
  include_directories : [config_inc, test_common_inc],
  dependencies : [pose_field_renderer_dep, benchmark_dep])
benchmark('bench_parse', bench_parse_exe, env : test_env, timeout : 300)
# Tracking figures on a real video's JSON lines (docs/TRACKING.md; run by
# scripts/measure-tracking.sh). A measurement program, not a test.
executable('track_video_figures', 'track_video_figures.cpp',
  dependencies : [pose_core_dep, gstpose_dep])
# bench_track: the tracker per frame against the number of people
# (docs/PERFORMANCE.md).
bench_track_exe = executable('bench_track', 'bench_track.cpp',
  dependencies : [pose_core_dep, benchmark_dep])
benchmark('bench_track', bench_track_exe, env : test_env, timeout : 300)

# bench_engines: every shipped model per engine/precision/size/threads against
# the FMA peak (docs/PERFORMANCE.md). Not a `benchmark()`: it takes minutes.
bench_engines_exe = executable('bench_engines', 'bench_engines.cpp',
  include_directories : [config_inc, test_common_inc],
  dependencies : [pose_core_dep, benchmark_dep])

# bench_batch: batching frames of several streams into one forward against
# forwards side by side (docs/PERFORMANCE.md, "Batching across streams").
# A measurement program, not a test (each case loads the default model).
executable('bench_batch', 'bench_batch.cpp',
  include_directories : [config_inc, test_common_inc],
  dependencies : [pose_core_dep, benchmark_dep])
