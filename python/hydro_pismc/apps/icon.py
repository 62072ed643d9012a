"""The FMUs' icons (``model.png`` at the archive root, FMI 2.0 section 2.3), drawn with the
standard library only.

    hydro-pismc icon MODEL_IDENTIFIER OUT.png

Each icon is a 256 x 256 RGBA PNG: a rounded tile with a glyph on it, nothing from a font or a
plotting library. The plant shows a 3-link arm on its base with the hydraulic actuator at the
shoulder; the controller shows a sliding surface in the phase plane with a trajectory that reaches
it and slides to the origin; the pass-through benchmark FMUs show a plain block with an arrow
straight through (tinted like the FMU whose interface they copy).

Shapes are signed distance functions; a pixel is covered by ``clamp(0.5 - d, 0, 1)`` of a shape
whose boundary is ``d`` pixels away (one pixel of anti-aliasing), composited with premultiplied
alpha. Every coordinate is a literal (no trigonometry: libm may differ in the last bit between
platforms; only +, -, *, / and sqrt, which IEEE 754 rounds the same everywhere), so the same zlib
gives the same bytes.
"""

from __future__ import annotations

import math
import struct
import sys
import zlib
from pathlib import Path
from typing import Callable

SIZE = 256

Rgba = tuple[float, float, float, float]
# A shape: its signed distance (pixels, negative inside) at a pixel centre.
Distance = Callable[[float, float], float]


def _length(dx: float, dy: float) -> float:
    """sqrt is correctly rounded in IEEE 754 on every platform (math.hypot is not specified to be)."""
    return math.sqrt(dx * dx + dy * dy)


def _box_distance(x: float, y: float, cx: float, cy: float, hx: float, hy: float, radius: float) -> float:
    """Signed distance to the box centred on (cx, cy), half sizes hx, hy, corners rounded by radius."""
    qx, qy = abs(x - cx) - (hx - radius), abs(y - cy) - (hy - radius)
    return _length(max(qx, 0.0), max(qy, 0.0)) + min(max(qx, qy), 0.0) - radius


def _hex(code: str, alpha: float = 1.0) -> Rgba:
    return (int(code[1:3], 16) / 255, int(code[3:5], 16) / 255, int(code[5:7], 16) / 255, alpha)


class Canvas:
    """A premultiplied-alpha float image, transparent to start with."""

    def __init__(self, size: int = SIZE) -> None:
        self.size = size
        self.px = [[0.0, 0.0, 0.0, 0.0] for _ in range(size * size)]

    def fill(self, distance: Distance, box: tuple[float, float, float, float], color: Rgba) -> None:
        """Composite `color` over the image wherever `distance` says the shape is, inside `box`
        (x0, y0, x1, y1 in pixels; one pixel of margin is added for the anti-aliased edge)."""
        r, g, b, a = color
        x0, y0, x1, y1 = box
        for y in range(max(0, int(y0) - 1), min(self.size, int(math.ceil(y1)) + 2)):
            for x in range(max(0, int(x0) - 1), min(self.size, int(math.ceil(x1)) + 2)):
                cover = 0.5 - distance(x + 0.5, y + 0.5)
                if cover <= 0.0:
                    continue
                sa = a * (cover if cover < 1.0 else 1.0)
                p = self.px[y * self.size + x]
                keep = 1.0 - sa
                p[0] = r * sa + p[0] * keep
                p[1] = g * sa + p[1] * keep
                p[2] = b * sa + p[2] * keep
                p[3] = sa + p[3] * keep

    def png(self) -> bytes:
        """The image as an 8-bit RGBA PNG (straight alpha, filter type 0, zlib level 9)."""
        rows = bytearray()
        for y in range(self.size):
            rows.append(0)  # filter type None
            for p in self.px[y * self.size : (y + 1) * self.size]:
                a = p[3]
                if a <= 0.0:
                    rows += b"\0\0\0\0"
                    continue
                rows += bytes(min(255, int(c / a * 255.0 + 0.5)) for c in p[:3])
                rows.append(min(255, int(a * 255.0 + 0.5)))

        def chunk(kind: bytes, data: bytes) -> bytes:
            return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

        ihdr = struct.pack(">IIBBBBB", self.size, self.size, 8, 6, 0, 0, 0)
        return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(bytes(rows), 9)) + chunk(b"IEND", b"")

    # Shapes ------------------------------------------------------------------------------------

    def capsule(self, ax: float, ay: float, bx: float, by: float, radius: float, color: Rgba) -> None:
        """A segment from (ax, ay) to (bx, by) with round caps, `radius` thick on each side."""
        dx, dy = bx - ax, by - ay
        length2 = dx * dx + dy * dy

        def d(x: float, y: float) -> float:
            t = ((x - ax) * dx + (y - ay) * dy) / length2 if length2 > 0 else 0.0
            t = 0.0 if t < 0.0 else 1.0 if t > 1.0 else t
            return _length(x - ax - t * dx, y - ay - t * dy) - radius

        box = (min(ax, bx) - radius, min(ay, by) - radius, max(ax, bx) + radius, max(ay, by) + radius)
        self.fill(d, box, color)

    def polyline(self, points: list[tuple[float, float]], radius: float, color: Rgba) -> None:
        """Connected capsules; each pixel is painted once (the union), so a translucent colour
        does not darken where segments meet."""
        segments = list(zip(points, points[1:]))

        def d(x: float, y: float) -> float:
            best = math.inf
            for (ax, ay), (bx, by) in segments:
                dx, dy = bx - ax, by - ay
                t = ((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy)
                t = 0.0 if t < 0.0 else 1.0 if t > 1.0 else t
                best = min(best, _length(x - ax - t * dx, y - ay - t * dy))
            return best - radius

        xs, ys = [p[0] for p in points], [p[1] for p in points]
        self.fill(d, (min(xs) - radius, min(ys) - radius, max(xs) + radius, max(ys) + radius), color)

    def disc(self, cx: float, cy: float, radius: float, color: Rgba) -> None:
        self.fill(lambda x, y: _length(x - cx, y - cy) - radius, (cx - radius, cy - radius, cx + radius, cy + radius), color)

    def ring(self, cx: float, cy: float, radius: float, width: float, color: Rgba) -> None:
        """A circle's outline, `width` wide, centred on `radius`."""
        outer = radius + width / 2
        self.fill(lambda x, y: abs(_length(x - cx, y - cy) - radius) - width / 2,
                  (cx - outer, cy - outer, cx + outer, cy + outer), color)

    def rounded_box(self, x0: float, y0: float, x1: float, y1: float, radius: float, color: Rgba) -> None:
        """A rectangle with corners rounded by `radius`."""
        cx, cy, hx, hy = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2, (y1 - y0) / 2
        self.fill(lambda x, y: _box_distance(x, y, cx, cy, hx, hy, radius), (x0, y0, x1, y1), color)

    def polygon(self, points: list[tuple[float, float]], color: Rgba) -> None:
        """A convex polygon, vertices clockwise on screen (y down). The distance is the largest
        distance to an edge's line: exact along the edges, which is where anti-aliasing looks."""
        edges = []
        for (ax, ay), (bx, by) in zip(points, points[1:] + points[:1]):
            nx, ny = by - ay, ax - bx  # outward normal for clockwise order with y down
            n = _length(nx, ny)
            edges.append((ax, ay, nx / n, ny / n))

        def d(x: float, y: float) -> float:
            return max((x - ax) * nx + (y - ay) * ny for ax, ay, nx, ny in edges)

        xs, ys = [p[0] for p in points], [p[1] for p in points]
        self.fill(d, (min(xs), min(ys), max(xs), max(ys)), color)

    def arrow(self, ax: float, ay: float, bx: float, by: float, width: float, head: float, color: Rgba) -> None:
        """A horizontal arrow from x = ax to its tip at x = bx (ay == by), pointing right."""
        assert ay == by and bx > ax, "arrows here are horizontal, pointing right"
        self.capsule(ax, ay, bx - head, by, width / 2, color)
        self.polygon([(bx - head, by - head * 0.6), (bx, by), (bx - head, by + head * 0.6)], color)


# Palette
INK = _hex("#1f2a36")
STEEL = _hex("#5b6b7c")
OIL = _hex("#d98a1c")
LINK = _hex("#e8edf2")
PLANT_TILE = _hex("#2f6f9f")
CONTROLLER_TILE = _hex("#3b8a5a")
WHITE = _hex("#ffffff")
SURFACE = _hex("#f2c14e")


def _tile(c: Canvas, color: Rgba) -> None:
    """The rounded square every icon sits on, with a faint inner border."""
    c.rounded_box(8, 8, 248, 248, 36, color)
    c.fill(lambda x, y: abs(_box_distance(x, y, 128, 128, 114, 114, 30)) - 1.5, (14, 14, 242, 242), (1.0, 1.0, 1.0, 0.25))


def plant(c: Canvas) -> None:
    """A 3-link arm on its base: shoulder (with the hydraulic rotary actuator drawn as an orange
    ring), elbow, wrist, a two-finger gripper."""
    _tile(c, PLANT_TILE)
    # Base: a plinth and the turret that carries joint 1.
    c.rounded_box(44, 200, 148, 222, 6, INK)
    c.rounded_box(74, 168, 118, 204, 6, STEEL)
    shoulder, elbow, wrist, tool = (96, 160), (156, 96), (204, 124), (214, 164)
    # Links, dark outline first, then the light body.
    for (ax, ay), (bx, by), r in ((shoulder, elbow, 15), (elbow, wrist, 12), (wrist, tool, 9)):
        c.capsule(ax, ay, bx, by, r + 3, INK)
        c.capsule(ax, ay, bx, by, r, LINK)
    # Gripper fingers at the tool point (the last link points down and a little right).
    c.capsule(214, 164, 200, 190, 4, INK)
    c.capsule(214, 164, 230, 188, 4, INK)
    # Joints: the shoulder's actuator (oil orange), elbow and wrist.
    c.disc(*shoulder, 20, INK)
    c.ring(*shoulder, 14, 6, OIL)
    c.disc(*shoulder, 6, LINK)
    for (x, y), r in ((elbow, 14), (wrist, 11)):
        c.disc(x, y, r, INK)
        c.disc(x, y, r - 6, OIL)
    # A hydraulic line from the base to the shoulder.
    c.polyline([(60, 200), (60, 150), (76, 150)], 3, OIL)


def controller(c: Canvas) -> None:
    """The phase plane (e, de/dt) with the sliding surface s = 0 and a trajectory that reaches
    it and slides along it into the origin."""
    _tile(c, CONTROLLER_TILE)
    c.rounded_box(30, 30, 226, 226, 18, (1.0, 1.0, 1.0, 0.92))
    # Axes with arrow heads.
    c.capsule(46, 128, 196, 128, 2, INK)
    c.polygon([(196, 120), (212, 128), (196, 136)], INK)
    c.capsule(128, 210, 128, 60, 2, INK)
    c.polygon([(120, 60), (128, 44), (136, 60)], INK)
    # The sliding surface s = de/dt + lambda e = 0, a line through the origin.
    c.capsule(58, 58, 198, 198, 6, SURFACE)
    c.capsule(58, 58, 198, 198, 2, _hex("#b8860b"))
    # Reaching phase from the lower left (a smooth curve as fixed points), then the slide.
    reach = [(58, 200), (70, 188), (80, 172), (86, 154), (90, 136), (96, 112), (104, 104)]
    slide = [(104, 104), (116, 116), (124, 124)]
    c.polyline(reach, 4, CONTROLLER_TILE)
    c.polyline(slide, 4, _hex("#c0392b"))
    c.disc(58, 200, 7, CONTROLLER_TILE)
    c.disc(128, 128, 8, _hex("#c0392b"))


def pass_through(c: Canvas, tile: Rgba) -> None:
    """A plain block with an arrow straight through it: the benchmark floor."""
    _tile(c, tile)
    c.rounded_box(82, 72, 174, 184, 14, INK)
    c.rounded_box(90, 80, 166, 176, 10, WHITE)
    c.arrow(30, 128, 226, 128, 14, 28, INK)
    c.arrow(34, 128, 222, 128, 6, 20, WHITE)


DRAW: dict[str, Callable[[Canvas], None]] = {
    "HydraulicManipulator": plant,
    "PismcController": controller,
    "PassThroughPlant": lambda c: pass_through(c, PLANT_TILE),
    "PassThroughController": lambda c: pass_through(c, CONTROLLER_TILE),
}


def icon(model_identifier: str) -> bytes:
    """The model.png bytes of one FMU (KeyError for a model without an icon)."""
    try:
        draw = DRAW[model_identifier]
    except KeyError:
        raise KeyError(f"{model_identifier}: no icon; add its drawing to hydro_pismc.apps.icon.DRAW") from None
    c = Canvas()
    draw(c)
    return c.png()


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 2 or args[0] not in DRAW:
        print(f"usage: hydro-pismc icon {{{','.join(DRAW)}}} OUT.png", file=sys.stderr)
        return 2
    Path(args[1]).write_bytes(icon(args[0]))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
