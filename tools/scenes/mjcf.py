"""Small helpers to write MJCF scene files (python3 standard library only).

Used by tools/scenes/gen_scenes.py; the generated XML is committed under scenes/, so nobody needs to
run this to use the scenes. Units: metres, degrees for yaw."""

import math


def f(v):
    """Compact number formatting for XML attributes."""
    s = f"{v:.4f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def vec(*vs):
    return " ".join(f(v) for v in vs)


class Scene:
    """Collects MJCF fragments: assets, static world geoms, bodies, custom numerics."""

    def __init__(self, name, comment):
        self.name = name
        self.comment = comment
        self.assets = []
        self.geoms = []
        self.bodies = []
        self.lights = []
        self.numerics = []
        self.count = {}

    def uid(self, prefix):
        n = self.count.get(prefix, 0) + 1
        self.count[prefix] = n
        return f"{prefix}_{n}"

    # -- assets -------------------------------------------------------------------------------
    def material(self, name, rgba, texture=None, texrepeat=None, specular=0.2, texuniform=False):
        attrs = f'name="{name}" rgba="{vec(*rgba)}" specular="{f(specular)}"'
        if texture:
            attrs += f' texture="{texture}"'
        if texrepeat:
            attrs += f' texrepeat="{vec(*texrepeat)}"'
        if texuniform:
            attrs += ' texuniform="true"'
        self.assets.append(f"    <material {attrs}/>")

    def texture(self, name, builtin, rgb1, rgb2, mark=None, random=None, markrgb=None, size=256):
        attrs = (f'name="{name}" type="2d" builtin="{builtin}" rgb1="{vec(*rgb1)}" '
                 f'rgb2="{vec(*rgb2)}" width="{size}" height="{size}"')
        if mark:
            attrs += f' mark="{mark}"'
        if markrgb:
            attrs += f' markrgb="{vec(*markrgb)}"'
        if random is not None:
            attrs += f' random="{f(random)}"'
        self.assets.append(f"    <texture {attrs}/>")

    def image_texture(self, name, file):
        """A texture from a PNG (path relative to the scene's folder). Cube type: every face of a box
        shows the whole image (a 2d texture would be projected across the box's thin sides)."""
        self.assets.append(f'    <texture name="{name}" type="cube" file="{file}"/>')
        self.material(name, (1, 1, 1, 1), texture=name)

    # -- static geometry (world body) -----------------------------------------------------------
    def box(self, center, half, material, yaw=0.0, name=None, indent=4, target=None):
        n = f' name="{name}"' if name else ""
        rot = f' euler="0 0 {f(math.degrees(yaw))}"' if yaw else ""
        line = (" " * indent + f'<geom{n} type="box" pos="{vec(*center)}" size="{vec(*half)}"'
                f'{rot} material="{material}"/>')
        (self.geoms if target is None else target).append(line)

    def cylinder(self, center, radius, half_height, material, name=None, indent=4, target=None):
        n = f' name="{name}"' if name else ""
        line = (" " * indent + f'<geom{n} type="cylinder" pos="{vec(*center)}" '
                f'size="{f(radius)} {f(half_height)}" material="{material}"/>')
        (self.geoms if target is None else target).append(line)

    def light(self, pos, diffuse=0.5, directional=False):
        d = ' directional="true"' if directional else ""
        self.lights.append(f'    <light pos="{vec(*pos)}" dir="0 0 -1" diffuse="{vec(diffuse, diffuse, diffuse)}"'
                           f' attenuation="1 0.05 0.01"{d} castshadow="false"/>')

    # -- walls --------------------------------------------------------------------------------
    def wall(self, x0, y0, x1, y1, material, height=2.8, thickness=0.15, gaps=()):
        """A straight wall from (x0, y0) to (x1, y1) (axis-aligned), with gaps [(a, b)] given as
        distances along the wall from its start (doorways)."""
        length = math.hypot(x1 - x0, y1 - y0)
        ux, uy = (x1 - x0) / length, (y1 - y0) / length
        cuts = [0.0]
        for a, b in sorted(gaps):
            cuts += [a, b]
        cuts.append(length)
        for i in range(0, len(cuts), 2):
            a, b = cuts[i], cuts[i + 1]
            if b - a < 1e-6:
                continue
            mid = 0.5 * (a + b)
            cx, cy = x0 + ux * mid, y0 + uy * mid
            hx = 0.5 * (b - a) + (0.5 * thickness if abs(ux) > 0.5 else 0.0)
            hy = 0.5 * (b - a) + (0.5 * thickness if abs(uy) > 0.5 else 0.0)
            if abs(ux) > 0.5:
                half = (hx, 0.5 * thickness, 0.5 * height)
            else:
                half = (0.5 * thickness, hy, 0.5 * height)
            self.box((cx, cy, 0.5 * height), half, material)

    # -- furniture ----------------------------------------------------------------------------
    def round_table(self, x, y, radius=0.45, height=0.75, top="wood", leg="metal", target=None):
        self.cylinder((x, y, height - 0.015), radius, 0.015, top, target=target)
        self.cylinder((x, y, 0.5 * (height - 0.03)), 0.04, 0.5 * (height - 0.03), leg, target=target)
        self.cylinder((x, y, 0.015), 0.25, 0.015, leg, target=target)

    def square_table(self, x, y, half=0.4, height=0.75, top="wood", leg="metal", yaw=0.0,
                     target=None):
        self.box((x, y, height - 0.02), (half, half, 0.02), top, yaw=yaw, target=target)
        c, s = math.cos(yaw), math.sin(yaw)
        h = half - 0.05
        leg_h = 0.5 * (height - 0.04)
        for dx, dy in ((h, h), (h, -h), (-h, h), (-h, -h)):
            self.box((x + c * dx - s * dy, y + s * dx + c * dy, leg_h), (0.025, 0.025, leg_h), leg,
                     yaw=yaw, target=target)

    def chair_geoms(self, x, y, yaw, seat_mat, frame_mat, target, indent=4):
        """A chair at (x, y) facing yaw (the direction a seated person looks): 0.44 m seat at 0.45 m,
        four legs, backrest to 0.9 m."""
        c, s = math.cos(yaw), math.sin(yaw)

        def at(dx, dy):
            return x + c * dx - s * dy, y + s * dx + c * dy

        self.box((x, y, 0.45), (0.22, 0.22, 0.02), seat_mat, yaw=yaw, indent=indent, target=target)
        for dx, dy in ((0.19, 0.19), (0.19, -0.19), (-0.19, 0.19), (-0.19, -0.19)):
            lx, ly = at(dx, dy)
            self.box((lx, ly, 0.215), (0.018, 0.018, 0.215), frame_mat, yaw=yaw, indent=indent,
                     target=target)
        bx, by = at(-0.2, 0)
        self.box((bx, by, 0.7), (0.02, 0.22, 0.2), seat_mat, yaw=yaw, indent=indent, target=target)

    def chair(self, x, y, yaw, seat_mat="chair", frame_mat="metal"):
        self.chair_geoms(x, y, yaw, seat_mat, frame_mat, self.geoms)

    def free_chair(self, name, x, y, yaw, seat_mat="chair_free", frame_mat="metal"):
        lines = []
        self.chair_geoms(0, 0, 0, seat_mat, frame_mat, lines, indent=6)
        body = [f'    <body name="{name}" pos="{vec(x, y, 0.002)}" euler="0 0 {f(math.degrees(yaw))}">',
                f'      <freejoint name="{name}_free"/>']
        # 6 kg chair (density 180 kg/m^3 over its geoms' volume) on the floor layer (contype /
        # conaffinity 2): it rests on the floor and the robot can push it, static furniture ignores it.
        # Legs as capsules: one floor contact each (a box leg makes four, and the contact solver's
        # cost grows with the contacts).
        leg = 'type="box"'
        for l in lines:
            if 'size="0.018 0.018 0.215"' in l:
                l = l.replace(leg, 'type="capsule"').replace('size="0.018 0.018 0.215"',
                                                             'size="0.018 0.197"')
            body.append(l.replace("/>", ' density="180" contype="2" conaffinity="2"/>'))
        body.append("    </body>")
        self.bodies.append("\n".join(body))

    def person(self, name, x, y, shirt, height=1.72):
        """A walking person as a mocap body (scripted by scenarios). Its geoms are visible to the
        camera but do not collide (contype 0): people step aside, they don't shove the robot."""
        hip = 0.9 * height / 1.72
        lines = [f'    <body name="{name}" mocap="true" pos="{vec(x, y, 0)}">',
                 f'      <geom type="capsule" fromto="0 0.09 0.08 0 0.09 {f(hip)}" size="0.07" '
                 f'material="trousers" contype="0" conaffinity="0"/>',
                 f'      <geom type="capsule" fromto="0 -0.09 0.08 0 -0.09 {f(hip)}" size="0.07" '
                 f'material="trousers" contype="0" conaffinity="0"/>',
                 f'      <geom type="box" pos="0 0 {f(hip + 0.3)}" size="0.12 0.2 0.3" '
                 f'material="{shirt}" contype="0" conaffinity="0"/>',
                 f'      <geom type="sphere" pos="0 0 {f(height - 0.12)}" size="0.11" '
                 f'material="skin" contype="0" conaffinity="0"/>',
                 "    </body>"]
        self.bodies.append("\n".join(lines))

    def start_pose(self, x, y, yaw):
        self.numerics.append(
            "    <!-- Robot start pose in the world: x (m), y (m), yaw (rad). -->\n"
            f'    <numeric name="robot_start" data="{vec(x, y, yaw)}"/>')

    # -- output -------------------------------------------------------------------------------
    def write(self, path, extent_comment=""):
        out = [f"<!-- {self.comment}",
               "     Generated by tools/scenes/gen_scenes.py (edit the script, not this file). -->",
               f'<mujoco model="{self.name}">',
               '  <include file="../models/service_robot.xml"/>',
               "  <visual>",
               '    <map znear="0.01" zfar="10"/>',
               '    <quality shadowsize="2048"/>',
               '    <headlight ambient="0.35 0.35 0.35" diffuse="0.3 0.3 0.3"/>',
               "  </visual>",
               "  <asset>"] + self.assets + ["  </asset>", "  <worldbody>"]
        out += self.lights + self.geoms + self.bodies
        out += ["  </worldbody>", "  <custom>"] + self.numerics + ["  </custom>", "</mujoco>", ""]
        with open(path, "w") as fh:
            fh.write("\n".join(out))
