# CI's rule for rerunning a sanitized test whose only failure was LeakSanitizer's own
# tracer crashing at exit (.ci/rerun-lsan-crashes.py).
ci_python = find_program('python3')
test('test_rerun_lsan_crashes', ci_python,
  args : [files('test_rerun_lsan_crashes.py')],
  timeout : 60)

# lib/pose's rooms: includes run down only (scripts/check-layering.py).
test('test_layering', ci_python,
  args : [files('test_layering.py')],
  timeout : 60)
