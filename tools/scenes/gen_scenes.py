#!/usr/bin/env python3
"""Generates the testbed's MJCF scenes (scenes/restaurant.xml, corridor_loop.xml, office.xml).

Run from the repository root: python3 tools/scenes/gen_scenes.py. Standard library only. The scenes
include the robot by reference (models/service_robot.xml) and state a robot start pose
(custom numeric "robot_start"). World frame: x east, y north, z up, metres; the floor is z = 0."""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mjcf import Scene  # noqa: E402
from posters import poster, write_png  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def common_materials(s):
    s.texture("floor_tiles", "checker", (0.62, 0.52, 0.40), (0.55, 0.45, 0.34), mark="edge",
              markrgb=(0.3, 0.25, 0.2))
    s.material("floor", (1, 1, 1, 1), texture="floor_tiles", texrepeat=(1, 1), texuniform=True)
    s.texture("plaster", "flat", (0.86, 0.84, 0.78), (0.8, 0.8, 0.8), mark="random", random=0.02,
              markrgb=(0.6, 0.58, 0.55))
    s.material("wall", (1, 1, 1, 1), texture="plaster", texrepeat=(2, 2), texuniform=True)
    s.material("wall_accent", (0.55, 0.2, 0.18, 1))
    s.material("wall_blue", (0.3, 0.42, 0.6, 1))
    s.material("ceiling", (0.95, 0.95, 0.95, 1))
    s.material("wood", (0.55, 0.35, 0.2, 1))
    s.material("dark_wood", (0.3, 0.18, 0.1, 1))
    s.material("metal", (0.5, 0.5, 0.55, 1), specular=0.6)
    s.material("chair", (0.7, 0.15, 0.12, 1))
    s.material("chair_green", (0.2, 0.5, 0.3, 1))
    s.material("chair_free", (0.9, 0.75, 0.1, 1))
    s.material("door", (0.45, 0.28, 0.15, 1))
    s.material("pillar", (0.75, 0.72, 0.68, 1))
    s.material("trousers", (0.15, 0.17, 0.25, 1))
    s.material("skin", (0.85, 0.68, 0.55, 1))
    s.material("shirt_red", (0.8, 0.1, 0.15, 1))
    s.material("shirt_white", (0.95, 0.95, 0.95, 1))
    s.material("plant", (0.15, 0.5, 0.15, 1))
    s.texture("painting_a", "checker", (0.9, 0.6, 0.1), (0.1, 0.3, 0.7), size=64)
    s.material("painting_a", (1, 1, 1, 1), texture="painting_a", texrepeat=(2, 2))
    s.texture("painting_b", "gradient", (0.9, 0.2, 0.3), (0.1, 0.7, 0.5), size=64)
    s.material("painting_b", (1, 1, 1, 1), texture="painting_b")


def poster_textures(s, seeds):
    """Textures poster_<seed> (scenes/textures/poster_<seed>.png, written here) for the given seeds,
    and the door sign every scene repeats on purpose."""
    folder = os.path.join(ROOT, "scenes", "textures")
    os.makedirs(folder, exist_ok=True)
    for k in list(seeds) + ["sign"]:
        name = f"poster_{k:02d}" if k != "sign" else "door_sign"
        write_png(os.path.join(folder, name + ".png"), 128, 128, poster(k if k != "sign" else 999))
        s.image_texture(name, f"textures/{name}.png")


class Posters:
    """Hands out the next poster image, one per wall poster: no two places in a scene share one
    (except the door sign)."""

    def __init__(self, s, first, count):
        poster_textures(s, range(first, first + count))
        self.s, self.next, self.end = s, first, first + count

    def put(self, x, y, facing, width=0.8, height=0.6, z=0.8, material=None):
        """A poster flat on the wall face through (x, y), facing '+x', '-x', '+y' or '-y'."""
        if material is None:
            assert self.next < self.end, "more posters than images"
            material = f"poster_{self.next:02d}"
            self.next += 1
        t = 0.01  # half thickness: the poster stands 2 cm off the wall
        sign = 1.0 if facing[0] == "+" else -1.0
        if facing[1] == "y":
            self.s.box((x, y + sign * t, z), (0.5 * width, t, 0.5 * height), material)
        else:
            self.s.box((x + sign * t, y, z), (t, 0.5 * width, 0.5 * height), material)

    def sign(self, x, y, facing):
        """The door sign (the same image at every door)."""
        self.put(x, y, facing, width=0.3, height=0.3, z=1.15, material="door_sign")


def floor_and_ceiling(s, xmin, xmax, ymin, ymax, height=2.8):
    cx, cy = 0.5 * (xmin + xmax), 0.5 * (ymin + ymax)
    hx, hy = 0.5 * (xmax - xmin) + 2.0, 0.5 * (ymax - ymin) + 2.0
    # contype/conaffinity 3: the floor is on both collision layers (models/service_robot.xml).
    s.geoms.append(f'    <geom name="floor" type="plane" pos="{cx} {cy} 0" size="{hx} {hy} 0.1" '
                   'contype="3" conaffinity="3" material="floor"/>')
    s.box((cx, cy, height + 0.05), (hx - 2.0, hy - 2.0, 0.05), "ceiling", name="ceiling")


def chairs_around(s, x, y, kind, mat="chair"):
    """Four chairs around a table at (x, y); seats 0.62 m from the centre, facing the table."""
    d = 0.62
    for k in range(4):
        a = k * 0.5 * math.pi + (0.25 * math.pi if kind == "round" else 0.0)
        s.chair(x + d * math.cos(a), y + d * math.sin(a), a + math.pi, seat_mat=mat)


def painting(s, x, y, axis, material, width=0.9, height=0.6, z=1.6):
    """A framed picture on a wall: axis 'x' for a wall along x (thin in y), 'y' otherwise."""
    half = (0.5 * width, 0.015, 0.5 * height) if axis == "x" else (0.015, 0.5 * width, 0.5 * height)
    s.box((x, y, z), half, material)


def restaurant():
    """15 x 10 m dining room: walls with an entrance door and a kitchen door, a bar counter with
    stools along the north wall, 11 tables (round and square, legs, four chairs each), two pillars,
    plants; a free chair and two people (mocap) for scenarios. The robot loops on the two lanes
    y = -1.65 and y = +1.65 joined at x = -6.6 and x = +5.9 around the middle row of tables."""
    s = Scene("restaurant", "Restaurant dining room, 15 m x 10 m (x in [-7.5, 7.5], y in [-5, 5]).")
    common_materials(s)
    s.material("bar_top", (0.15, 0.15, 0.17, 1), specular=0.8)
    s.material("bar_front", (0.4, 0.22, 0.12, 1))
    s.material("shelf", (0.35, 0.25, 0.2, 1))
    s.material("bottles", (0.2, 0.45, 0.25, 1), specular=0.9)
    floor_and_ceiling(s, -7.5, 7.5, -5, 5)
    for x, y in ((-4, -2.5), (3, -2.5), (-4, 2.5), (3, 2.5), (0, 0)):
        s.light((x, y, 2.7), diffuse=0.35)
    # Walls (inner faces at x = +-7.425, y = +-4.925). Entrance: 1.2 m gap in the south wall at
    # x in [5.5, 6.7]; kitchen door: a 0.9 m closed door in the north wall at x in [3, 3.9].
    s.wall(-7.5, -5, 7.5, -5, "wall", gaps=[(13.0, 14.2)])
    s.wall(-7.5, 5, 7.5, 5, "wall", gaps=[(10.5, 11.4)])
    s.wall(-7.5, -5, -7.5, 5, "wall_accent")
    s.wall(7.5, -5, 7.5, 5, "wall_blue")
    s.box((3.45, 5.0, 1.05), (0.45, 0.03, 1.05), "door", name="kitchen_door")
    s.box((3.45, 5.0, 2.45), (0.45, 0.075, 0.35), "wall")  # lintel above the door
    s.box((5.5, -4.45, 1.05), (0.03, 0.45, 1.05), "door", name="entrance_door")  # swung open
    s.box((6.1, -5.0, 2.45), (0.6, 0.075, 0.35), "wall")
    # Bar: counter 5 m long, 1.1 m high, with a back shelf and five stools.
    s.box((-4.0, 4.0, 0.55), (2.5, 0.3, 0.55), "bar_front", name="bar_counter")
    s.box((-4.0, 3.95, 1.12), (2.55, 0.38, 0.02), "bar_top")
    s.box((-4.0, 4.75, 0.9), (2.5, 0.17, 0.9), "shelf")
    for i in range(6):
        s.box((-6.0 + 0.8 * i, 4.62, 1.45), (0.05, 0.05, 0.13), "bottles")
    for i in range(5):
        x = -6.0 + i
        s.cylinder((x, 3.25, 0.74), 0.18, 0.03, "chair_green")
        s.cylinder((x, 3.25, 0.37), 0.025, 0.36, "metal")
        s.cylinder((x, 3.25, 0.015), 0.2, 0.015, "metal")
    # Pillars in the south row of tables.
    for x in (-0.5, 2.5):
        s.box((x, -3.3, 1.4), (0.2, 0.2, 1.4), "pillar", name=s.uid("pillar"))
    # Tables: south row, middle row (inside the loop), north-east group.
    layout = [(-5.0, -3.3, "round"), (-2.0, -3.3, "square"), (1.0, -3.3, "round"),
              (4.0, -3.3, "square"),
              (-5.0, 0.0, "square"), (-2.0, 0.0, "round"), (1.0, 0.0, "square"), (4.0, 0.0, "round"),
              (1.5, 3.4, "round"), (4.5, 3.55, "square"), (6.5, 3.6, "round")]
    for x, y, kind in layout:
        if kind == "round":
            s.round_table(x, y)
        else:
            s.square_table(x, y)
    for i, (x, y, kind) in enumerate(layout):
        if (x, y) == (1.0, 0.0):
            continue  # its south chair is the free chair below
        chairs_around(s, x, y, kind, mat="chair" if i % 2 == 0 else "chair_green")
    # Table (1, 0): three fixed chairs and one free chair (south side) that scenarios can move.
    for a in (0.0, 0.5 * math.pi, math.pi):
        s.chair(1.0 + 0.62 * math.cos(a), 0.62 * math.sin(a), a + math.pi, seat_mat="chair_green")
    s.free_chair("chair_free", 1.0, -0.62, 0.5 * math.pi)
    # Plants and a host stand by the entrance.
    for x, y in ((-7.0, -4.5), (7.0, -4.5), (7.0, 1.0), (-7.0, 2.3)):
        s.cylinder((x, y, 0.25), 0.2, 0.25, "dark_wood")
        s.cylinder((x, y, 0.85), 0.3, 0.35, "plant")
    s.box((6.9, -3.2, 0.55), (0.25, 0.35, 0.55), "dark_wood", name="host_stand")
    painting(s, -7.42, -1.0, "y", "painting_a")
    painting(s, -7.42, 1.5, "y", "painting_b")
    painting(s, 0.0, -4.92, "x", "painting_b", width=1.4)
    painting(s, 7.42, -0.5, "y", "painting_a", width=1.2)
    # Posters below the paintings, where no bar, door or plant stands (each image once).
    p = Posters(s, 0, 20)
    for x in (-6.0, -3.5, -1.0, 2.0, 4.5):
        p.put(x, -4.925, "+y")
    for x in (0.0, 1.8, 5.2, 6.7):
        p.put(x, 4.925, "-y")
    for y in (-3.5, 0.3, 3.5):
        p.put(-7.425, y, "+x")
    for y in (-1.8, 2.6, 4.0):
        p.put(7.425, y, "-x")
    p.sign(3.45 + 0.75, 4.925, "-y")  # by the kitchen door
    # People (mocap): a waiter along the bar, a guest by the east wall.
    s.person("person_1", -6.0, 2.55, "shirt_white")
    s.person("person_2", 6.9, -2.0, "shirt_red")
    s.start_pose(-6.6, -1.65, 0.0)
    s.write(os.path.join(ROOT, "scenes", "restaurant.xml"))


def corridor_loop():
    """The paper's experiment: a rectangular corridor loop, outer 40 x 20 m, 2.5 m wide, around a
    central block of rooms. Door niches, pillars, notice boards and a few benches and cabinets break
    the long walls (a featureless corridor is a known hard case for scan matching)."""
    s = Scene("corridor_loop", "Corridor loop 40 m x 20 m (outer walls x in [-20, 20], y in [-10, 10]),"
              " 2.5 m wide, around a central block.")
    common_materials(s)
    s.material("board", (0.2, 0.35, 0.6, 1))
    s.material("cabinet", (0.6, 0.6, 0.62, 1))
    floor_and_ceiling(s, -20, 20, -10, 10)
    # At most 7 lights a scene: OpenGL's fixed pipeline has 8, MuJoCo's headlight takes one.
    for x, y in ((-12, -8.75), (12, -8.75), (-12, 8.75), (12, 8.75), (-18.75, 0), (18.75, 0)):
        s.light((x, y, 2.7), diffuse=0.45)
    # Outer walls (inner faces at +-19.925, +-9.925) and the central block (outer faces at
    # x = +-17.5, y = +-7.5), walls 0.15 m thick.
    s.wall(-20, -10, 20, -10, "wall")
    s.wall(-20, 10, 20, 10, "wall")
    s.wall(-20, -10, -20, 10, "wall_accent")
    s.wall(20, -10, 20, 10, "wall_blue")
    t = 0.15
    bx, by = 17.5 - 0.5 * t, 7.5 - 0.5 * t
    s.wall(-bx, -by, bx, -by, "wall")
    s.wall(-bx, by, bx, by, "wall")
    s.wall(-bx, -by, -bx, by, "wall")
    s.wall(bx, -by, bx, by, "wall")
    s.box((0, 0, 1.4), (bx - 0.1, by - 0.1, 1.4), "wall", name="central_block")
    # Door niches in the block's long walls (doors recessed 0.12 m) every 6 m, alternating sides.
    for i, x in enumerate(range(-15, 16, 6)):
        for y, sign in ((-7.5, -1), (7.5, 1)):
            if (i + (sign > 0)) % 2 == 0:
                s.box((x, y + sign * 0.02, 1.05), (0.5, 0.03, 1.05), "door")
                s.box((x - 0.56, y + sign * 0.06, 1.1), (0.06, 0.06, 1.1), "dark_wood")
                s.box((x + 0.56, y + sign * 0.06, 1.1), (0.06, 0.06, 1.1), "dark_wood")
    # Pilasters on the outer long walls every 5 m (0.3 x 0.2 m).
    for x in range(-17, 18, 5):
        s.box((x, -9.825, 1.4), (0.15, 0.1, 1.4), "pillar")
        s.box((x + 2, 9.825, 1.4), (0.15, 0.1, 1.4), "pillar")
    for y in (-5, 0, 5):
        s.box((-19.825, y + 1, 1.4), (0.1, 0.15, 1.4), "pillar")
        s.box((19.825, y - 1, 1.4), (0.1, 0.15, 1.4), "pillar")
    # Notice boards, benches, cabinets, a plant.
    for x in (-12, 4, 14):
        painting(s, x, -9.9, "x", "board", width=1.5, height=1.0, z=1.5)
    for x in (-6, 9):
        painting(s, x, 9.9, "x", "painting_a", width=1.0, height=0.7)
    s.box((-8.5, 9.6, 0.23), (0.8, 0.2, 0.23), "wood")  # bench
    s.box((11.5, -9.6, 0.23), (0.8, 0.2, 0.23), "wood")
    s.box((-19.55, -4.0, 0.9), (0.3, 0.45, 0.9), "cabinet")
    s.box((19.55, 3.0, 0.6), (0.3, 0.6, 0.6), "cabinet")
    s.cylinder((19.5, -9.5, 0.25), 0.2, 0.25, "dark_wood")
    s.cylinder((19.5, -9.5, 0.85), 0.3, 0.35, "plant")
    # Posters between the pilasters, doors and boards (each image once), a sign at every door (the
    # same image: doors that look alike on purpose).
    p = Posters(s, 0, 72)
    for i in range(15):
        x = -18.5 + 2.5 * i
        if all(abs(x - b) > 1.2 for b in (-12, 4, 14)):  # not under a notice board
            p.put(x, -9.925, "+y")
    for i in range(14):
        p.put(-16.25 + 2.5 * i, 9.925, "-y")
    for i in range(12):
        p.put(-16.5 + 3.0 * i, -7.5, "-y")
        p.put(-16.5 + 3.0 * i, 7.5, "+y")
    for y in (-7.5, -1.5, 3.5, 8.0):
        p.put(-19.925, y, "+x")
    for y in (-8.0, -3.5, 1.5, 7.0):
        p.put(19.925, y, "-x")
    for y in (-5.0, -1.0, 3.0, 6.0):
        p.put(-17.5, y, "-x")
    for y in (-6.0, -2.0, 2.0, 5.5):
        p.put(17.5, y, "+x")
    for i, x in enumerate(range(-15, 16, 6)):
        for y, sign in ((-7.5, -1), (7.5, 1)):
            if (i + (sign > 0)) % 2 == 0:
                p.sign(x + 0.8, y, "-y" if sign < 0 else "+y")
    s.start_pose(-15.0, -8.75, 0.0)
    s.write(os.path.join(ROOT, "scenes", "corridor_loop.xml"))


def desk(s, x, y, yaw_deg):
    """A 1.6 x 0.8 m desk (top 0.74 m) with panel legs, a drawer unit, a monitor and a chair."""
    yaw = math.radians(yaw_deg)
    c, si = math.cos(yaw), math.sin(yaw)

    def at(dx, dy):
        return x + c * dx - si * dy, y + si * dx + c * dy

    s.box((x, y, 0.725), (0.8, 0.4, 0.015), "desk_top", yaw=yaw)
    for dx in (-0.77, 0.77):
        px, py = at(dx, 0)
        s.box((px, py, 0.355), (0.02, 0.38, 0.355), "metal", yaw=yaw)
    px, py = at(0.5, 0.05)
    s.box((px, py, 0.3), (0.2, 0.28, 0.3), "cabinet", yaw=yaw)
    px, py = at(0, 0.28)
    s.box((px, py, 0.98), (0.3, 0.02, 0.2), "screen", yaw=yaw)
    cx, cy = at(0, -0.65)
    s.cylinder((cx, cy, 0.47), 0.25, 0.04, "chair_green")
    s.cylinder((cx, cy, 0.23), 0.03, 0.22, "metal")
    s.cylinder((cx, cy, 0.02), 0.3, 0.02, "metal")
    bx, by = at(0, -0.88)
    s.box((bx, by, 0.8), (0.22, 0.03, 0.25), "chair_green", yaw=yaw)


def office():
    """An office floor, 20 x 12 m: an open-plan area with two rows of desks and low partitions, a
    closed meeting room with a door, a kitchenette and a sofa corner (as the paper's second figure: a
    room and an office area). The robot loops around the desk block on x = -7.7, x = 2.0,
    y = -1.0 and y = 4.3."""
    s = Scene("office", "Office floor 20 m x 12 m (x in [-10, 10], y in [-6, 6]).")
    common_materials(s)
    s.material("desk_top", (0.85, 0.82, 0.75, 1))
    s.material("cabinet", (0.45, 0.45, 0.48, 1))
    s.material("screen", (0.05, 0.05, 0.05, 1), specular=0.9)
    s.material("partition", (0.35, 0.45, 0.55, 1))
    s.material("glass", (0.6, 0.75, 0.8, 1))
    s.material("sofa", (0.5, 0.2, 0.45, 1))
    floor_and_ceiling(s, -10, 10, -6, 6)
    for x, y in ((-6, -3), (0, -3), (6, -3), (-6, 2.5), (0, 2.5), (7, 3.75)):
        s.light((x, y, 2.7), diffuse=0.35)
    s.wall(-10, -6, 10, -6, "wall")
    s.wall(-10, 6, 10, 6, "wall")
    s.wall(-10, -6, -10, 6, "wall_accent")
    s.wall(10, -6, 10, 6, "wall_blue")
    # Meeting room in the north-east: x in [4, 10], y in [1.5, 6], door 1 m at x in [5, 6].
    s.wall(4, 1.5, 10, 1.5, "wall", gaps=[(1.0, 2.0)])
    s.wall(4, 1.5, 4, 6, "wall")
    s.box((7.0, 3.75, 0.725), (1.5, 0.6, 0.025), "desk_top")  # meeting table
    for dx in (-1.3, 1.3):
        s.box((7.0 + dx, 3.75, 0.355), (0.04, 0.5, 0.355), "metal")
    for i in range(3):
        s.chair(6.0 + i, 2.75, 0.5 * math.pi, seat_mat="chair")
        s.chair(6.0 + i, 4.75, -0.5 * math.pi, seat_mat="chair")
    s.box((5.03, 1.95, 1.05), (0.03, 0.45, 1.05), "door")  # door, hinged at x = 5, open inward
    painting(s, 9.92, 3.75, "y", "painting_a", width=1.6, height=1.0)
    # Open-plan area: two rows of four desks facing each other across a partition.
    for i in range(4):
        x = -6.0 + 2.0 * i
        desk(s, x, 0.9, 0.0)
        desk(s, x, 2.5, 180.0)
    s.box((-3.0, 1.7, 0.6), (4.0, 0.03, 0.6), "partition")
    # Second block: desks along the west wall facing it.
    for y in (-2.5, -0.5):
        desk(s, -9.4, y, 90.0)
    # Kitchenette on the south wall, a sofa corner, filing cabinets.
    s.box((4.5, -5.6, 0.45), (1.5, 0.3, 0.45), "cabinet")
    s.box((4.5, -5.6, 0.92), (1.52, 0.32, 0.02), "desk_top")
    s.box((7.0, -5.6, 0.9), (0.35, 0.3, 0.9), "metal")  # fridge
    s.box((8.8, -3.0, 0.22), (0.45, 1.0, 0.22), "sofa")
    s.box((9.2, -3.0, 0.6), (0.12, 1.0, 0.4), "sofa")
    s.box((7.6, -3.0, 0.22), (0.4, 0.4, 0.22), "wood")  # coffee table
    for x in (-3.0, -2.4, -1.8):
        s.box((x, 5.6, 0.65), (0.28, 0.3, 0.65), "cabinet")
    s.box((0.0, -3.0, 0.6), (1.2, 0.03, 0.6), "partition")
    s.box((1.0, -2.4, 0.6), (0.03, 0.6, 0.6), "partition")
    s.cylinder((2.5, 5.5, 0.25), 0.2, 0.25, "dark_wood")
    s.cylinder((2.5, 5.5, 0.85), 0.3, 0.35, "plant")
    painting(s, -2.0, -5.92, "x", "painting_b", width=1.2)
    # Posters where no desk, kitchenette or sofa stands (each image once), a sign by the door.
    p = Posters(s, 20, 20)
    for x in (-8.5, -6.0, -4.0, -0.5, 2.0, 9.0):
        p.put(x, -5.925, "+y")
    for x in (-8.0, -5.5, 0.5):
        p.put(x, 5.925, "-y")
    for y in (-4.8, 2.0, 4.5):
        p.put(-9.925, y, "+x")
    for y in (-5.2, -0.6, 0.8):
        p.put(9.925, y, "-x")
    for y in (2.5, 4.5):
        p.put(3.925, y, "-x")
    p.sign(6.3, 1.425, "-y")
    s.person("person_1", 2.0, -4.5, "shirt_red")
    s.start_pose(-7.7, -1.0, 0.0)
    s.write(os.path.join(ROOT, "scenes", "office.xml"))


if __name__ == "__main__":
    restaurant()
    corridor_loop()
    office()
    print("wrote scenes/restaurant.xml, scenes/corridor_loop.xml, scenes/office.xml")
