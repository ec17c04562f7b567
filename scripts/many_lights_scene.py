#!/usr/bin/env python3
"""Writes assets/scenes/many_lights.toml: a floor with 1 024 small coloured point lights of
range 1.2 on a jittered grid, and a few shiny objects among them (the many-lights example).
Deterministic: the same file on every run."""
import math, os

n = 32
side = 30.0
out = ["# 1 024 small point lights of range 1.2 over a 30 x 30 floor: clustered light lists.",
       "# Written by scripts/many_lights_scene.py.",
       "[output]", "width = 1280", "height = 720", "",
       "[camera]", "eye = [0.0, 9.0, 13.0]", "target = [0.0, 0.0, 1.5]", "fov_y = 50.0", "far = 80.0", "",
       "[materials.floor]", "diffuse = [0.55, 0.55, 0.6]", "specular = [0.35, 0.35, 0.35]", "shininess = 40.0", "",
       "[materials.chrome]", "diffuse = [0.1, 0.1, 0.1]", "specular = [0.9, 0.9, 0.9]", "shininess = 120.0", "",
       "[materials.white]", "diffuse = [0.8, 0.8, 0.8]", "specular = [0.4, 0.4, 0.4]", "shininess = 60.0", "",
       "[[lights]]", 'kind = "ambient"', "color = [0.02, 0.02, 0.03]", ""]
objects = [("sphere", "chrome", "radius = 1.0", (-2.5, 1.0, 0.5)), ("sphere", "white", "radius = 0.6", (1.8, 0.6, 2.5)),
           ("torus", "chrome", "major = 0.9\nminor = 0.3", (2.5, 0.3, -1.0)), ("cube", "white", "size = 1.2", (0.0, 0.6, -3.0))]
# (x, z, horizontal bounding radius + 0.4, top) of each object: no light closer than that.
clear = [(-2.5, 0.5, 1.4, 2.0), (1.8, 2.5, 1.0, 1.2), (2.5, -1.0, 1.6, 0.6), (0.0, -3.0, 1.25, 1.2)]
seed = 12345
def rnd():
    global seed
    seed = (seed * 1103515245 + 12345) % (1 << 31)
    return seed / (1 << 31)
for i in range(n):
    for j in range(n):
        x = ((i + 0.2 + 0.6 * rnd()) / n - 0.5) * side
        z = ((j + 0.2 + 0.6 * rnd()) / n - 0.5) * side
        h = rnd()
        y = 0.3
        for cx, cz, reach, top in clear:
            if math.hypot(x - cx, z - cz) < reach:
                y = top + 0.4  # hover over an object rather than sit inside or against it
        r, g, b = (0.5 + 0.5 * math.cos(6.283 * (h + k / 3)) for k in range(3))
        out += ["[[lights]]", 'kind = "point"', f"position = [{x:.3f}, {y:.1f}, {z:.3f}]",
                f"color = [{r:.3f}, {g:.3f}, {b:.3f}]", "intensity = 0.35", "range = 1.2", ""]
for shape, material, size, (x, y, z) in [("plane", "floor", f"size = {side}", (0.0, 0.0, 0.0))] + objects:
    out += ["[[objects]]", f'shape = "{shape}"', f'material = "{material}"', size, f"translate = [{x}, {y}, {z}]", ""]
path = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "assets/scenes/many_lights.toml")
open(path, "w").write("\n".join(out))
print("wrote", path)
