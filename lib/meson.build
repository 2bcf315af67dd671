subdir('pose')
subdir('gst/pose')
