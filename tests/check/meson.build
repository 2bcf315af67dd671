# tests/check: see the files here
