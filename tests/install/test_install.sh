#!/usr/bin/env bash
# What a user gets from `meson install`, used from the installed files alone:
# installs the build into a temporary staging folder (DESTDIR), fills the
# installed models folder with the installed gst-pose-fetch-model (from the
# local copy ../shared/models), then, with the source and build trees hidden
# (a tmpfs mounted over the source tree in a private mount namespace), runs
# with no LD_LIBRARY_PATH (the stage is a prefix outside the dynamic linker's
# path: the plugin and the tools find libgstpose-1.0 through their RUNPATH)
#   1. a gst-launch-1.0 pipeline (posepaf with no model setting, no
#      GST_POSE_MODEL_DIR) that must find the 3 people of the sample image,
#   2. a C program compiled with `pkg-config --cflags --libs gstreamer-pose-1.0`
#      (and -Wl,-rpath to the prefix's libdir, as docs/USAGE.md says) that runs
#      the same pipeline and reads GstPoseMeta,
#   3. a Python GI script (GstPose typelib) that does the same,
#   4. the installed gst-pose-eval (--help: it loads),
#   5. the installed-prefix command of examples/pose_print.py's docstring, as
#      written, which must print exactly the 5 frames it asks for,
# and checks that no installed file contains the source or build path and that
# libgstpose-1.0 exports only its C API (nm -D).
#
#   test_install.sh BUILD_ROOT SOURCE_ROOT PREFIX LIBDIR BINDIR PLUGINSDIR SYSTEM_PLUGINSDIR gir|no-gir
#
# no-gir (built with -Dintrospection=disabled): no GIR/typelib checks, no Python step.
# Exit 77 (skipped) without ../shared/data or ../shared/models.
set -euo pipefail
build="$(readlink -f "$1")" source="$(readlink -f "$2")" prefix="$3" libdir="$4" bindir="$5" pluginsdir="$6" system_plugins="$7" gir="${8:-gir}"
SKIP=77

shared="$(readlink -f "$source/../shared" || true)"
image="$shared/data/images/tfpose-p3.jpg"
if [ -z "$shared" ] || [ ! -f "$image" ] || [ ! -d "$shared/models" ]; then
  echo "SKIP: ../shared/data/images/tfpose-p3.jpg or ../shared/models not found"
  exit $SKIP
fi

tmp="$(mktemp -d /tmp/gst-pose-install-XXXXXX)"
trap 'rm -rf "$tmp"' EXIT
stage="$tmp/stage"
meson install -C "$build" --no-rebuild --destdir "$stage" --quiet >"$tmp/install.log" 2>&1 || {
  cat "$tmp/install.log"; echo "FAIL: meson install"; exit 1; }
root="$stage$prefix"  # the installed prefix
abs() { case "$1" in /*) echo "$stage$1" ;; *) echo "$root/$1" ;; esac; }
lib="$(abs "$libdir")" bin="$(abs "$bindir")" plugins="$(abs "$pluginsdir")"

fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; else echo "ok: $2"; fi; }

check '[ -f "$plugins/libgstpose.so" ]' "plugin installed in $pluginsdir"
check '[ -f "$lib/libgstpose-1.0.so.0" ]' "libgstpose-1.0 installed"
check '[ -f "$root/include/gstreamer-1.0/gst/pose/pose_meta.h" ]' "headers installed"
check '[ -f "$lib/pkgconfig/gstreamer-pose-1.0.pc" ]' "pkg-config file installed"
if [ "$gir" = gir ]; then
  check '[ -f "$lib/girepository-1.0/GstPose-1.0.typelib" ]' "typelib installed"
  check '[ -f "$root/share/gir-1.0/GstPose-1.0.gir" ]' "GIR installed"
fi
check '[ -x "$bin/gst-pose-fetch-model" ]' "gst-pose-fetch-model installed"
check '[ -f "$root/share/gst-pose/model-catalogue.txt" ]' "models catalogue installed"
# RUNPATH: libgstpose-1.0 resolves inside the stage for the plugin and the tool.
for f in "$plugins/libgstpose.so" "$bin/gst-pose-eval"; do
  runpath="$(readelf -d "$f" | sed -n 's/.*(RUNPATH).*\[\(.*\)\]/\1/p')"
  resolved="$(env -u LD_LIBRARY_PATH ldd "$f" | awk '$1 == "libgstpose-1.0.so.0" {print $3}')"
  check '[ -n "$runpath" ] && [ "$(readlink -f "$resolved")" = "$(readlink -f "$lib/libgstpose-1.0.so.0")" ]' \
    "$(basename "$f") finds the installed libgstpose-1.0 through its RUNPATH (${runpath:-none}; ldd: ${resolved:-not found})"
done

# No build machine path in anything installed (a compiled-in default would show
# here): the data sections of binaries (not their debug info, which names the
# source files by design), all of text files.
: >"$tmp/leaks"
while IFS= read -r -d '' f; do
  if [ "$(head -c 4 "$f" | od -An -c | tr -d ' ')" = '177ELF' ]; then
    for sec in .rodata .data .data.rel.ro; do
      readelf -p "$sec" "$f" 2>/dev/null
    done | grep -qF -e "$source" -e "$build" && echo "$f" >>"$tmp/leaks"
  elif grep -qF -e "$source" -e "$build" "$f"; then
    echo "$f" >>"$tmp/leaks"
  fi
done < <(find "$stage" -type f -print0)
if [ -s "$tmp/leaks" ]; then
  echo "FAIL: installed files contain the source or build path:"; sed 's/^/  /' "$tmp/leaks"; fail=1
else
  echo "ok: no installed file contains the source or build path"
fi
# The library's boundary: C API only (GST_POSE_API), no C++ symbols.
cxx="$(nm -D --defined-only "$lib/libgstpose-1.0.so.0" | awk '{print $3}' | grep -v '^gst_' | grep -v '^_\(init\|fini\|edata\|end\|_bss_start\)$' || true)"
check '[ -z "$cxx" ]' "libgstpose-1.0 exports only gst_* symbols${cxx:+ (also: $(echo $cxx | head -c 300))}"
check '! grep -q "Requires.private" "$lib/pkgconfig/gstreamer-pose-1.0.pc"' "pkg-config: no Requires.private"

# Models into the installed models folder, with the installed tool.
"$bin/gst-pose-fetch-model" --from "$shared/models" >"$tmp/fetch.log" 2>&1 || {
  cat "$tmp/fetch.log"; echo "FAIL: gst-pose-fetch-model"; exit 1; }
ir="$root/share/gst-pose/models/omz-human-pose-estimation-0001/FP16-INT8/human-pose-estimation-0001"
check '[ -f "$ir.xml" ] && [ ! -L "$ir.xml" ] && [ -f "$ir.bin" ] && [ ! -L "$ir.bin" ]' \
  "gst-pose-fetch-model copied the default model (Lightweight OpenPose IR) into share/gst-pose/models"
check '[ -f "$root/share/gst-pose/models/tf-pose-mobilenet-v2-small/graph_opt.pb" ] && [ ! -L "$root/share/gst-pose/models/tf-pose-mobilenet-v2-small/graph_opt.pb" ]' \
  "gst-pose-fetch-model copied the fast model into share/gst-pose/models"

# pkg-config: the .pc is relocatable (prefix=${pcfiledir}/..., meson's
# pkgconfig.relocatable, set by default_options on a fresh setup); a build dir
# set up before that option gets a copy pointed at the stage instead.
pcdir="$lib/pkgconfig"
if ! grep -q '^prefix=${pcfiledir}' "$pcdir/gstreamer-pose-1.0.pc"; then
  echo "note: gstreamer-pose-1.0.pc is not relocatable (meson configure -Dpkgconfig.relocatable=true); using a copy with prefix=$root"
  mkdir -p "$tmp/pkgconfig"
  sed "s|^prefix=.*|prefix=$root|" "$pcdir/gstreamer-pose-1.0.pc" >"$tmp/pkgconfig/gstreamer-pose-1.0.pc"
  pcdir="$tmp/pkgconfig"
fi

# examples/pose_print.py's installed-prefix command, as its docstring writes
# it (the first command after "Installed ("), run from a folder laid out as
# a checkout's root: examples/pose_print.py and ../shared.
pose_print_cmd="$(awk '/^Installed \(/ {want = 1; next} want && /^    [^ ]/ {sub(/^    /, ""); print; exit}' "$source/examples/pose_print.py")"
mkdir -p "$tmp/checkout/examples"
cp "$source/examples/pose_print.py" "$tmp/checkout/examples/"
ln -s "$shared" "$tmp/shared"
check '[ -n "$pose_print_cmd" ]' "examples/pose_print.py documents its installed-prefix command ($pose_print_cmd)"

# The programs that run from the prefix alone.
cat >"$tmp/count_people.c" <<'EOF'
/* Runs posepaf ! poseparse on an image and prints the people found. */
#include <gst/gst.h>
#include <gst/pose/pose_meta.h>

int main (int argc, char **argv) {
  gst_init (&argc, &argv);
  gchar *desc = g_strdup_printf ("filesrc location=\"%s\" ! jpegdec ! videoconvert ! posepaf ! "
                                 "poseparse ! appsink name=sink", argv[1]);
  GError *err = NULL;
  GstElement *pipe = gst_parse_launch (desc, &err);
  g_free (desc);
  if (!pipe) { g_printerr ("pipeline: %s\n", err->message); return 1; }
  GstElement *sink = gst_bin_get_by_name (GST_BIN (pipe), "sink");
  gst_element_set_state (pipe, GST_STATE_PLAYING);
  GstSample *sample = NULL;
  g_signal_emit_by_name (sink, "pull-preroll", &sample);
  int people = -1;
  if (sample) {
    GstPoseMeta *meta = gst_buffer_get_pose_meta (gst_sample_get_buffer (sample));
    people = meta ? (int) gst_pose_meta_get_n_people (meta) : -1;
    gst_sample_unref (sample);
  }
  gst_element_set_state (pipe, GST_STATE_NULL);
  gst_object_unref (sink);
  gst_object_unref (pipe);
  g_print ("people: %d\n", people);
  return people > 0 ? 0 : 1;
}
EOF
cat >"$tmp/count_people.py" <<'EOF'
import sys
import gi
gi.require_version("Gst", "1.0")
gi.require_version("GstPose", "1.0")
from gi.repository import Gst, GstPose
Gst.init(None)
pipe = Gst.parse_launch(f'filesrc location="{sys.argv[1]}" ! jpegdec ! videoconvert ! posepaf ! '
                        'poseparse ! appsink name=sink')
pipe.set_state(Gst.State.PLAYING)
sample = pipe.get_by_name("sink").emit("pull-preroll")
meta = GstPose.get_pose_meta(sample.get_buffer()) if sample else None
people = meta.get_n_people() if meta else -1
pipe.set_state(Gst.State.NULL)
print("people:", people)
sys.exit(0 if people > 0 else 1)
EOF

# Everything below sees only the prefix: a fresh environment, and (where the
# kernel allows an unprivileged mount namespace) the source tree, build tree
# included, replaced by an empty tmpfs.
cat >"$tmp/from_prefix.sh" <<EOF
set -u
cd "$tmp"
export GST_PLUGIN_PATH_1_0="$plugins" GST_PLUGIN_SYSTEM_PATH_1_0="$system_plugins"
export GST_REGISTRY_1_0="$tmp/registry.bin" GST_REGISTRY_FORK=no OPENCV_LOG_LEVEL=ERROR
export GI_TYPELIB_PATH="$lib/girepository-1.0"
export PKG_CONFIG_PATH="$pcdir"
unset GST_POSE_MODEL_DIR GST_POSE_SOURCE_ROOT LD_LIBRARY_PATH
fail=0
if [ -e "$source/meson.build" ]; then echo "note: source tree still visible (no mount namespace)"; else echo "ok: source and build trees hidden"; fi
gst-launch-1.0 -q filesrc location="$image" ! jpegdec ! videoconvert ! posepaf ! poseparse \
  ! posemeta location="$tmp/people.jsonl" ! fakesink >"$tmp/launch.log" 2>&1 \
  && people="\$(/usr/bin/python3 -c 'import json, sys; print(len(json.loads(open(sys.argv[1]).readline())["people"]))' "$tmp/people.jsonl")" \
  && [ "\$people" = 3 ] && echo "ok: gst-launch-1.0 pipeline found the 3 people" \
  || { cat "$tmp/launch.log"; echo "FAIL: gst-launch-1.0 pipeline from the prefix (people: \${people:-none})"; fail=1; }
flags="\$(pkg-config --cflags --libs gstreamer-pose-1.0) -Wl,-rpath,\$(pkg-config --variable=libdir gstreamer-pose-1.0)" \
  || { echo "FAIL: pkg-config gstreamer-pose-1.0"; fail=1; }
cc -std=c11 -Wall -Werror -o "$tmp/count_people" "$tmp/count_people.c" \$flags \
  && "$tmp/count_people" "$image" && echo "ok: C program built with pkg-config found people" \
  || { echo "FAIL: C program (pkg-config flags: \$flags)"; fail=1; }
if [ "$gir" = gir ]; then
  /usr/bin/python3 "$tmp/count_people.py" "$image" && echo "ok: Python GI script found people" \
    || { echo "FAIL: Python GI script"; fail=1; }
  (cd "$tmp/checkout" && eval "$pose_print_cmd") >"$tmp/pose_print.log" 2>&1 \
    && [ "\$(grep -c '^frame ' "$tmp/pose_print.log")" = 5 ] && grep -q '^5 frames, ' "$tmp/pose_print.log" \
    && echo "ok: examples/pose_print.py's installed command printed exactly 5 frames" \
    || { tail -5 "$tmp/pose_print.log"; echo "FAIL: examples/pose_print.py from the prefix: $pose_print_cmd"; fail=1; }
else
  echo "note: built without introspection: no Python GI step"
fi
"$bin/gst-pose-eval" --help >"$tmp/eval.log" 2>&1 && grep -q 'gst-pose-eval' "$tmp/eval.log" \
  && echo "ok: the installed gst-pose-eval runs" \
  || { cat "$tmp/eval.log"; echo "FAIL: the installed gst-pose-eval does not run"; fail=1; }
exit \$fail
EOF
env_keep=(PATH="/usr/bin:/bin" HOME="$tmp" LANG=C.UTF-8)
if unshare -rm true 2>/dev/null; then
  hide="mount -t tmpfs none '$source'"
  [ "${build#$source/}" = "$build" ] && hide="$hide && mount -t tmpfs none '$build'"
  env -i "${env_keep[@]}" unshare -rm bash -c "$hide && bash '$tmp/from_prefix.sh'" || fail=1
else
  echo "note: no unprivileged mount namespace; the trees stay visible (the path check above still applies)"
  env -i "${env_keep[@]}" bash "$tmp/from_prefix.sh" || fail=1
fi
exit $fail
