# tests/bench: see the files here
