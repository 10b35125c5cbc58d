#!/usr/bin/env python3
"""Writes scenes/fog-room.json and scenes/rooms-10x10.json (the paper's figure 8).

One room is 4 x 2.5 x 4 units with a table and four chairs, one ceiling light and
homogeneous fog. The 10 x 10 version joins a grid of those rooms by door openings in
the inner walls, with a light in every room; the camera stays in the first room, so
the two renders show the same picture and differ only in the rest of the scene.

Usage: scripts/make_room_scenes.py   (deterministic; rerun after editing)
"""
import json
import os

ROOM, HEIGHT, WALL = 4.0, 2.5, 0.1
DOOR_W, DOOR_H = 1.0, 2.0


def box(lo, hi, material):
    return {"type": "box", "min": [round(v, 4) for v in lo],
            "max": [round(v, 4) for v in hi], "material": material}


def furniture(cx, cz):
    shapes = []
    # Table: a top on four legs.
    top_y = 0.75
    shapes.append(box([cx - 0.6, top_y - 0.05, cz - 0.4], [cx + 0.6, top_y, cz + 0.4], "table"))
    for sx in (-1, 1):
        for sz in (-1, 1):
            x, z = cx + sx * 0.52, cz + sz * 0.32
            shapes.append(box([x - 0.04, 0, z - 0.04], [x + 0.04, top_y - 0.05, z + 0.04], "table"))
    # Four chairs around it, backs facing away from the table.
    for (dx, dz) in ((0, -0.75), (0, 0.75), (-0.95, 0), (0.95, 0)):
        x, z = cx + dx, cz + dz
        seat_y = 0.45
        shapes.append(box([x - 0.22, seat_y - 0.04, z - 0.22], [x + 0.22, seat_y, z + 0.22], "chair"))
        for sx in (-1, 1):
            for sz in (-1, 1):
                lx, lz = x + sx * 0.18, z + sz * 0.18
                shapes.append(box([lx - 0.025, 0, lz - 0.025], [lx + 0.025, seat_y - 0.04, lz + 0.025], "chair"))
        # Back rest on the side away from the table.
        if dz != 0:
            bz = z + (0.2 if dz > 0 else -0.2)
            shapes.append(box([x - 0.22, seat_y, bz - 0.025], [x + 0.22, seat_y + 0.5, bz + 0.025], "chair"))
        else:
            bx = x + (0.2 if dx > 0 else -0.2)
            shapes.append(box([bx - 0.025, seat_y, z - 0.22], [bx + 0.025, seat_y + 0.5, z + 0.22], "chair"))
    return shapes


def wall(axis, at, lo, hi, door):
    """A wall in the plane `axis` = at (axis 'x' or 'z'), spanning [lo, hi] along the
    other horizontal axis, with a centred door opening when `door`."""
    def slab(a, b, y0, y1):
        if axis == "x":
            return box([at - WALL / 2, y0, a], [at + WALL / 2, y1, b], "wall")
        return box([a, y0, at - WALL / 2], [b, y1, at + WALL / 2], "wall")
    if not door:
        return [slab(lo, hi, 0, HEIGHT)]
    mid = (lo + hi) / 2
    return [slab(lo, mid - DOOR_W / 2, 0, HEIGHT), slab(mid + DOOR_W / 2, hi, 0, HEIGHT),
            slab(mid - DOOR_W / 2, mid + DOOR_W / 2, DOOR_H, HEIGHT)]


def scene(n):
    extent = n * ROOM
    x0 = z0 = -ROOM / 2
    shapes = [
        {"type": "quad", "center": [x0 + extent / 2, 0, z0 + extent / 2], "normal": [0, 1, 0],
         "size": [extent, extent], "material": "floor"},
        {"type": "quad", "center": [x0 + extent / 2, HEIGHT, z0 + extent / 2], "normal": [0, -1, 0],
         "size": [extent, extent], "material": "wall"},
    ]
    for i in range(n + 1):
        for j in range(n):
            inner = 0 < i < n
            shapes += wall("x", x0 + i * ROOM, z0 + j * ROOM, z0 + (j + 1) * ROOM, inner)
            shapes += wall("z", z0 + i * ROOM, x0 + j * ROOM, x0 + (j + 1) * ROOM, inner)
    for i in range(n):
        for j in range(n):
            cx, cz = i * ROOM, j * ROOM
            shapes += furniture(cx, cz - 0.3)
            shapes.append({"type": "quad", "center": [cx, HEIGHT - 0.01, cz], "normal": [0, -1, 0],
                           "size": [0.8, 0.8], "material": "wall", "emission": 12})
    return {
        "camera": {"type": "pinhole", "eye": [1.4, 1.6, 1.7], "look_at": [-0.1, 0.55, -0.4],
                   "up": [0, 1, 0], "fov": 55},
        "film": {"width": 352, "height": 288},
        "render": {"integrator": "pt", "seed": 1, "spp": 64, "mutations_per_pixel": 500,
                   "max_depth": 32},
        "materials": {
            "wall": {"type": "lambert", "albedo": 0.7},
            "floor": {"type": "ward", "diffuse": 0.35, "specular": 0.15, "roughness": 0.2},
            "table": {"type": "lambert", "albedo": [0.45, 0.3, 0.18]},
            "chair": {"type": "lambert", "albedo": [0.25, 0.3, 0.55]},
        },
        "shapes": shapes,
        "media": [{"type": "homogeneous", "sigma_a": 0.01, "sigma_s": 0.06,
                   "phase": {"type": "hg", "g": 0.4}}],
    }


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = os.path.join(here, "..", "scenes")
    for name, n in (("fog-room.json", 1), ("rooms-10x10.json", 10)):
        with open(os.path.join(out, name), "w") as f:
            json.dump(scene(n), f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
