#!/usr/bin/python3
"""Print what a biped HDF5 file holds: its root attributes, then every group and dataset
with shape, type, units and column names. An example of reading biped's files with h5py,
as they are (no biped code needed).

Usage: /usr/bin/python3 scripts/read_run.py FILE.h5 [--strict]

--strict: exit 1 if a dataset lacks "units", or a 2-D/3-D dataset lacks "columns".
Needs h5py and numpy (Debian: python3-h5py); exit code 2 on a usage or open error.
"""
import sys


def text(value):
    """An attribute value as text: str as is, bytes decoded, arrays joined by ', '."""
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if hasattr(value, "tolist") and not isinstance(value, str):
        value = value.tolist()
    if isinstance(value, list):
        return "[" + ", ".join(text(v) for v in value) + "]"
    return str(value)


def short(s, limit=72):
    s = s.replace("\n", "\\n")
    return s if len(s) <= limit else s[: limit - 3] + "..."


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    strict = "--strict" in argv[1:]
    if len(args) != 1:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        import h5py
    except ImportError:
        print("read_run.py: h5py is missing (apt-get install python3-h5py)", file=sys.stderr)
        return 2
    try:
        f = h5py.File(args[0], "r")
    except OSError as e:
        print(f"read_run.py: cannot open {args[0]}: {e}", file=sys.stderr)
        return 2

    problems = []
    with f:
        print(f"file {args[0]}")
        print("root attributes:")
        for name in sorted(f.attrs):
            print(f"  {name} = {short(text(f.attrs[name]))}")

        def visit(path, obj):
            if isinstance(obj, h5py.Group):
                print(f"/{path}/")
                return
            attrs = obj.attrs
            units = text(attrs["units"]) if "units" in attrs else None
            line = f"/{path}  shape {obj.shape}  {obj.dtype}  units [{units if units is not None else '-'}]"
            if "columns" in attrs:
                line += f"  columns {text(attrs['columns'])}"
            if "components" in attrs:
                line += f"  components {text(attrs['components'])}"
            if "value_names" in attrs:
                line += f"  values {text(attrs['value_names'])}"
            print(line)
            if units is None:
                problems.append(f"/{path}: no units")
            if len(obj.shape) >= 2 and "columns" not in attrs:
                problems.append(f"/{path}: no columns")
            if obj.size > 0 and obj.dtype.kind in "fiu":
                obj[()]  # read it whole: proves the data, not only the header, is readable

        print("objects:")
        f.visititems(visit)

    for p in problems:
        print(f"read_run.py: {p}", file=sys.stderr)
    return 1 if strict and problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
