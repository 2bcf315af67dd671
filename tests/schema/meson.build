# docs/gst-pose-1.schema.json checked against real posemeta output with
# python3-jsonschema (the system python, /usr/bin/python3). Skips (77) without it.
# Not in a sanitizer build: gst-launch-1.0 cannot load an ASan-built plugin.
schema_python = find_program('/usr/bin/python3', required : false)
if schema_python.found() and get_option('b_sanitize') == 'none'
  test('test_message_schema', schema_python,
    args : [files('test_message_schema.py')],
    depends : [gstpose_plugin],
    env : test_env,
    timeout : 180,
    is_parallel : false)
endif
