#!/usr/bin/env python3
"""Writes tests/data/plenoptisign_fixtures.toml: refocus distances and depth-of-field
borders computed by plenoptisign 1.1.3 (the model's author's implementation, GPL-3),
which tests/distance.rs compares refocus-hdl's own model with.

    python3 -m venv .venv && .venv/bin/pip install plenoptisign==1.1.3
    .venv/bin/python tools/plenoptisign_fixtures.py > tests/data/plenoptisign_fixtures.toml
"""
import math
import plenoptisign

# name, plenoptisign parameters (mm; df = inf: focused at infinity), shifts a.
CASES = [
    ("mainclass_defaults", {}, [0.05, 0.1, 0.5, 1.0, 2.0, 2.5, -1.0, 3.0]),
    ("defaults_focus_4000", {"df": 4000.0}, [0.0, 0.5, 1.0, 2.0, -0.5, -1.0]),
    ("short_lens_focus_1500",
     {"pp": 0.0055, "fs": 1.2, "pm": 0.1, "hh": 0.2, "dA": 80.0, "fU": 50.0,
      "HH": -10.0, "df": 1500.0, "f_num": 4.0, "M": 18.0}, [-0.3, 0.0, 0.7, 1.5, 3.0, 4.0]),
    ("long_lens_inf",
     {"pp": 0.0065, "fs": 2.0, "pm": 0.1, "hh": 0.3, "dA": 150.0, "fU": 100.0,
      "HH": 5.0, "f_num": 8.0, "M": 15.38}, [0.25, 1.0, 2.0, 4.0, 4.8]),
    ("macro_focus_600",
     {"pp": 0.0048, "fs": 1.6, "pm": 0.08, "hh": 0.25, "dA": 60.0, "fU": 90.0,
      "HH": 12.0, "df": 600.0, "f_num": 5.6, "M": 16.5}, [-0.2, 0.4, 1.0, 1.8]),
]

KEYS = {"pp": ("sensor", "pixel_pitch"), "fs": ("microlens", "focal_length"),
        "pm": ("microlens", "pitch"), "hh": ("microlens", "principal_spacing"),
        "fU": ("main_lens", "focal_length"), "HH": ("main_lens", "principal_spacing"),
        "dA": ("main_lens", "exit_pupil_distance"), "df": ("main_lens", "focus_distance"),
        "f_num": ("main_lens", "f_number"), "M": ("micro_image", "diameter_px")}


def num(x):
    return "inf" if math.isinf(x) else repr(float(x))


print("# plenoptisign 1.1.3 MainClass(data).refo() figures (mm from the micro-lens plane).")
print("# Regenerate: .venv/bin/python tools/plenoptisign_fixtures.py > tests/data/plenoptisign_fixtures.toml")
for name, data, shifts in CASES:
    full = plenoptisign.MainClass(data)  # its defaults for every key not given
    vals = {"pp": full.pp, "fs": full.fs, "pm": full.pm, "hh": full.hh, "fU": full.fU,
            "HH": full.HH, "dA": full.dA, "df": full.df, "f_num": full.fU / full.D, "M": full.M}
    print(f"\n[[case]]\nname = \"{name}\"")
    for k, v in vals.items():
        print(f"{k} = {num(v)}")
    for a in shifts:
        o = plenoptisign.MainClass(dict(data, a=a))
        o.refo()
        print(f"[[case.slice]]\na = {num(a)}")
        if "out of range" in o.console_msg:
            print("range = \"out\"")
        else:
            print(f"distance_mm = {num(o.d)}\nnear_mm = {num(o.d_m)}\nfar_mm = {num(o.d_p)}")
