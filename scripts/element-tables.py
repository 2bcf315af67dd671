#!/usr/bin/python3
"""Prints the property tables of docs/ELEMENTS.md from the elements themselves.

    GST_PLUGIN_PATH=build/gst /usr/bin/python3 scripts/element-tables.py posepaf poseparse

One Markdown table per element: name, type, range, default (the GParamSpec's),
when it may change, and the blurb. Needs python3-gi and gir1.2-gstreamer-1.0.
"""
import sys

import gi

gi.require_version("Gst", "1.0")
from gi.repository import GObject, Gst  # noqa: E402

SKIP = {"name", "parent"}  # and every inherited property (owner_type)


def is_enum(spec):
    return spec.value_type.is_a(GObject.TYPE_ENUM)


def value_range(spec):
    if is_enum(spec):
        values = spec.enum_class.__enum_values__
        return ", ".join(values[k].value_nick for k in sorted(values))
    if not hasattr(spec, "minimum"):
        return ""
    lo, hi = spec.minimum, spec.maximum
    fmt = (lambda x: "%g" % x) if isinstance(lo, float) else str
    return "%s .. %s" % (fmt(lo), fmt(hi))


def default_of(spec):
    d = spec.default_value
    if is_enum(spec):
        return d.value_nick
    if spec.value_type == GObject.TYPE_BOOLEAN:
        return "true" if d else "false"
    if spec.value_type == GObject.TYPE_STRING:
        return '"%s"' % (d or "")
    if isinstance(d, float):
        return "%g" % d
    return str(d)


def mutable(spec):
    if not spec.flags & GObject.ParamFlags.WRITABLE:
        return "read-only"
    if spec.flags & Gst.PARAM_MUTABLE_PLAYING:
        return "playing"
    if spec.flags & Gst.PARAM_MUTABLE_PAUSED:
        return "paused"
    return "ready"


def table(name):
    factory = Gst.ElementFactory.find(name)
    if factory is None:
        sys.exit("element-tables: no element '%s' (is GST_PLUGIN_PATH set to build/gst?)" % name)
    element = factory.create(None)
    rows = ["| property | type | range | default | mutable | description |",
            "|---|---|---|---|---|---|"]
    for spec in sorted(element.list_properties(), key=lambda s: s.name):
        if spec.name in SKIP or spec.owner_type != element.__gtype__:
            continue
        rows.append("| `%s` | %s | %s | %s | %s | %s |" % (
            spec.name, spec.value_type.name, value_range(spec), default_of(spec), mutable(spec),
            spec.blurb.replace("|", "\\|")))
    return "\n".join(rows)


def main():
    Gst.init(None)
    for i, name in enumerate(sys.argv[1:]):
        if i:
            print()
        print("### %s\n" % name)
        print(table(name))


if __name__ == "__main__":
    main()
