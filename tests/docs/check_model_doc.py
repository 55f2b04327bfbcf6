"""Checks that the table of defaults in docs/model.md is the library's.

Reads every parameter's name, unit, range and default through the public C
API (ctypes) and compares them with the rows of the "Default parameters"
table, in both directions, so that the page cannot drift from the code.
"""
import ctypes
import re
import sys


def library_params(path):
    lib = ctypes.CDLL(path)
    lib.rover_model_param_count.restype = ctypes.c_size_t
    lib.rover_model_param_info.argtypes = [ctypes.c_size_t] + [ctypes.c_void_p] * 5
    lib.rover_model_create.argtypes = [ctypes.c_void_p]
    lib.rover_model_get.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.POINTER(ctypes.c_double)]
    lib.rover_model_destroy.argtypes = [ctypes.c_void_p]
    model = ctypes.c_void_p()
    assert lib.rover_model_create(ctypes.byref(model)) == 0
    out = {}
    for i in range(lib.rover_model_param_count()):
        name, unit = ctypes.c_char_p(), ctypes.c_char_p()
        lo, hi, value = ctypes.c_double(), ctypes.c_double(), ctypes.c_double()
        integer = ctypes.c_int()
        assert lib.rover_model_param_info(i, ctypes.byref(name), ctypes.byref(unit), ctypes.byref(lo),
                                          ctypes.byref(hi), ctypes.byref(integer)) == 0
        assert lib.rover_model_get(model, name.value, ctypes.byref(value)) == 0
        out[name.value.decode()] = (unit.value.decode(), lo.value, hi.value, value.value)
    lib.rover_model_destroy(model)
    return out


def doc_params(path):
    text = open(path, encoding="utf-8").read()
    section = text.split("## Default parameters", 1)
    if len(section) != 2:
        sys.exit(f"{path}: no 'Default parameters' section")
    rows = {}
    for line in section[1].splitlines():
        m = re.match(r"\|\s*`([a-z0-9_]+)`\s*\|\s*([^|]+?)\s*\|\s*([^|]+?)\s*\|\s*\[([^,]+),\s*([^\]]+)\]\s*\|", line)
        if m:
            rows[m.group(1)] = (m.group(3), float(m.group(2)), float(m.group(4)), float(m.group(5)))
    return rows


def main():
    lib_path, doc_path = sys.argv[1], sys.argv[2]
    lib, doc = library_params(lib_path), doc_params(doc_path)
    errors = []
    for name, (unit, lo, hi, value) in lib.items():
        if name not in doc:
            errors.append(f"{name}: missing from the table")
            continue
        d_unit, d_value, d_lo, d_hi = doc[name]
        # The table shows values rounded to 6 significant digits.
        if float(f"{value:.6g}") != d_value:
            errors.append(f"{name}: the table says {d_value}, the library's default is {value!r}")
        if d_unit != unit:
            errors.append(f"{name}: the table's unit is {d_unit}, the library's is {unit}")
        if float(f"{lo:.6g}") != d_lo or float(f"{hi:.6g}") != d_hi:
            errors.append(f"{name}: the table's range is [{d_lo}, {d_hi}], the library's is [{lo}, {hi}]")
    for name in doc:
        if name not in lib:
            errors.append(f"{name}: in the table but not a parameter of the library")
    for e in errors:
        print(e)
    failed = {e.split(":", 1)[0] for e in errors}
    print(f"{len(set(lib) | set(doc)) - len(failed)} passed, {len(failed)} failed")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
