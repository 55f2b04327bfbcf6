"""Checks that the table of defaults in docs/model.md is the parameter list.

Three things must agree exactly: the one list of parameters in the source
(src/model/params_list.hpp, the X-macro every other part of the library is
generated from), the built library (read through the public C API with
ctypes, so a stale build is caught too) and the rows of the "Default
parameters" table of docs/model.md. For the table that means: one row per
parameter, in the list's order, no other row, and for each row the default
written as the shortest decimal that reads back as the list's value, the
unit, and the range ("[min, max]" for a real, "{min, ..., max}" for an
integer). So any hand edit of a default, unit, range, order or kind in the
table, or a parameter added to the list without its row, fails this check.

Usage: check_model_doc.py LIBRARY MODEL_MD PARAMS_LIST_HPP
"""
import ctypes
import re
import sys

ROW = re.compile(r"^\|\s*`([^`]*)`\s*\|\s*([^|]*?)\s*\|\s*([^|]*?)\s*\|\s*([^|]*?)\s*\|\s*([^|]*?)\s*\|\s*$")
ENTRY = re.compile(
    r'X\(\s*(\w+)\s*,\s*"([^"]*)"\s*,\s*([^,]+?)\s*,\s*([^,]+?)\s*,\s*(REAL|INTEGER)\s*,\s*([^,]+?)\s*,\s*"([^"]*)"\s*\)')


def number(text):
    """The shortest text that reads back as the value: 12, 0.0474, 0.001."""
    s = repr(float(text))
    return s[:-2] if s.endswith(".0") else s


def list_params(path):
    text = open(path, encoding="utf-8").read()
    body = text.split("#define ROVER_PARAMS(X)", 1)
    if len(body) != 2:
        sys.exit(f"{path}: no ROVER_PARAMS list")
    out = []
    for m in ENTRY.finditer(body[1]):
        name, unit, lo, hi, kind, default, doc = m.groups()
        out.append({"name": name, "unit": unit, "min": float(lo), "max": float(hi), "integer": kind == "INTEGER",
                    "default": float(default), "doc": doc})
    if not out:
        sys.exit(f"{path}: the ROVER_PARAMS list has no entries")
    return out


def library_params(path):
    lib = ctypes.CDLL(path)
    lib.rover_model_param_count.restype = ctypes.c_size_t
    lib.rover_model_param_info.argtypes = [ctypes.c_size_t] + [ctypes.c_void_p] * 5
    lib.rover_model_create.argtypes = [ctypes.c_void_p]
    lib.rover_model_get.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.POINTER(ctypes.c_double)]
    lib.rover_model_destroy.argtypes = [ctypes.c_void_p]
    model = ctypes.c_void_p()
    assert lib.rover_model_create(ctypes.byref(model)) == 0
    out = []
    for i in range(lib.rover_model_param_count()):
        name, unit = ctypes.c_char_p(), ctypes.c_char_p()
        lo, hi, value = ctypes.c_double(), ctypes.c_double(), ctypes.c_double()
        integer = ctypes.c_int()
        assert lib.rover_model_param_info(i, ctypes.byref(name), ctypes.byref(unit), ctypes.byref(lo),
                                          ctypes.byref(hi), ctypes.byref(integer)) == 0
        assert lib.rover_model_get(model, name.value, ctypes.byref(value)) == 0
        out.append({"name": name.value.decode(), "unit": unit.value.decode(), "min": lo.value, "max": hi.value,
                    "integer": bool(integer.value), "default": value.value})
    lib.rover_model_destroy(model)
    return out


def doc_rows(path):
    text = open(path, encoding="utf-8").read()
    section = text.split("\n## Default parameters", 1)
    if len(section) != 2:
        sys.exit(f"{path}: no 'Default parameters' section")
    section = section[1].split("\n## ", 1)[0]
    rows = []
    for line in section.splitlines():
        m = ROW.match(line)
        if m:
            rows.append(m.groups())
    return rows


def expected_range(p):
    lo, hi = number(p["min"]), number(p["max"])
    return f"{{{lo}, ..., {hi}}}" if p["integer"] else f"[{lo}, {hi}]"


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    lib_path, doc_path, list_path = sys.argv[1:]
    listed, built, rows = list_params(list_path), library_params(lib_path), doc_rows(doc_path)
    errors = []

    # The library is generated from the list: a difference is a stale build
    # or a parse error here, never something to fix in the doc.
    keys = ("name", "unit", "min", "max", "integer", "default")
    if [tuple(p[k] for k in keys) for p in listed] != [tuple(p[k] for k in keys) for p in built]:
        errors.append(f"{list_path} and the library {lib_path} disagree (rebuild the library?)")

    names = [r[0] for r in rows]
    for name in sorted({n for n in names if names.count(n) > 1}):
        errors.append(f"{name}: {names.count(name)} rows in the table")
    known = {p["name"] for p in listed}
    for name in names:
        if name not in known:
            errors.append(f"{name}: in the table but not in the parameter list")
    by_name = {r[0]: r for r in rows}
    for p in listed:
        row = by_name.get(p["name"])
        if row is None:
            errors.append(f"{p['name']}: missing from the table")
            continue
        _, default, unit, rng, why = row
        if default != number(p["default"]):
            errors.append(f"{p['name']}: the table says {default}, the list's default is {number(p['default'])}")
        if unit != p["unit"]:
            errors.append(f"{p['name']}: the table's unit is {unit}, the list's is {p['unit']}")
        if rng != expected_range(p):
            errors.append(f"{p['name']}: the table's range is {rng}, the list's is {expected_range(p)}")
        if not why:
            errors.append(f"{p['name']}: the table does not say why this value")
    listed_names = [p["name"] for p in listed]
    in_both = [n for n in names if n in known]
    if not errors and in_both != listed_names:
        errors.append("the table's rows are not in the list's order (" + ", ".join(listed_names) + ")")

    for e in errors:
        print(e)
    print(f"{len(listed)} parameters, {len(rows)} table rows, {len(errors)} problems")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
