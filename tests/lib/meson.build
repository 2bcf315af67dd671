# tests/lib: see the files here
