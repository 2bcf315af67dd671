# Hermetic test environment: our plugin from the build tree, the system's
# plugins from their install dir, a private registry, no forked scanner (so
# sanitizer builds load the plugin into the sanitized test process).
gst_system_plugins = gst_dep.get_variable(pkgconfig : 'pluginsdir')
test_env = environment()
test_env.set('GST_PLUGIN_PATH_1_0', plugin_build_dir)
test_env.set('GST_PLUGIN_SYSTEM_PATH_1_0', gst_system_plugins)
test_env.set('GST_REGISTRY_1_0', meson.current_build_dir() / 'registry.bin')
test_env.set('GST_REGISTRY_FORK', 'no')
test_env.set('GST_DEBUG', '*:2')
test_env.set('GST_POSE_SOURCE_ROOT', meson.project_source_root())
# The source tree's models (scripts/fetch-model.sh): uninstalled builds find
# them only through this search path (nothing installed knows the source tree).
test_env.append('GST_POSE_MODEL_DIR', meson.project_source_root() / 'models', separator : ':')
test_env.set('OPENCV_LOG_LEVEL', 'ERROR')
# No fork per check test: forking after OpenCV's, PoCL's or GStreamer's threads
# started deadlocks children (seen under ASan and with PoCL).
test_env.set('CK_FORK', 'no')

# OMP_NUM_THREADS=1: posepaf's default thread count for the oneDNN engine
# (threads=0) follows it. With libgomp worker threads left by a pipeline's
# streaming thread, LeakSanitizer's exit-time tracer crashed every time
# ("Tracer caught signal 11"; gst-pose-eval, poseparse tests); one thread
# makes no workers. The plain pass runs the engine on two threads.
add_test_setup('sanitized',
  env : ['ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:fast_unwind_on_malloc=0',
         'OMP_NUM_THREADS=1',
         'LSAN_OPTIONS=suppressions=' + meson.current_source_dir() / 'lsan.supp' + ':print_suppressions=0',
         'UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1'])

# tests/common: what several test programs share (pose_test_paths.h).
test_common_inc = include_directories('common')

subdir('lib')
foreach d : ['net', 'tflite', 'eval', 'opencl', 'gi', 'ci', 'schema']
  subdir(d)
endforeach
subdir('check')
if benchmark_dep.found()
  subdir('bench')
endif

# tests/install: meson install into a temporary DESTDIR, then a pipeline, a C
# program (pkg-config) and a Python GI script run from the prefix alone. Not in
# sanitizer builds (installed ASan objects need the runtime preloaded).
if get_option('b_sanitize') == 'none'
  subdir('install')
endif
