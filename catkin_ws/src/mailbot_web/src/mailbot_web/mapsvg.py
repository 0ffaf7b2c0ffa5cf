"""The map YAML drawn as SVG: the tape, the posts (clickable, named), the docks, and a layer for robots.

Map coordinates are metres with y up; SVG's y goes down, so y is flipped here and the page's script
places robots with the same `data-*` frame (x_svg = x - min_x + margin, y_svg = max_y - y + margin).
"""
from __future__ import annotations

from xml.sax.saxutils import escape, quoteattr

from mailbot_perception.maps import Map

MARGIN_M = 0.6


def _frame(world: Map):
    xs = [p.x for p in world.posts.values()] + [x for e in world.edges for x, _ in e.tape]
    ys = [p.y for p in world.posts.values()] + [y for e in world.edges for _, y in e.tape]
    return min(xs), max(xs), min(ys), max(ys)


def map_svg(world: Map) -> str:
    min_x, max_x, min_y, max_y = _frame(world)
    w, h = max_x - min_x + 2 * MARGIN_M, max_y - min_y + 2 * MARGIN_M

    def at(x: float, y: float) -> str:
        return f"{x - min_x + MARGIN_M:.3f},{max_y - y + MARGIN_M:.3f}"

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" id="map" class="map" viewBox="0 0 {w:.3f} {h:.3f}" '
           f'data-min-x="{min_x}" data-max-y="{max_y}" data-margin="{MARGIN_M}" '
           f'role="img" aria-label={quoteattr("map " + world.name)}>',
           f'<title>{escape(world.name)}</title>', '<g class="tape">']
    for e in world.edges:
        points = " ".join(at(x, y) for x, y in e.tape)
        out.append(f'<polyline class="tape" data-edge={quoteattr(e.a + "-" + e.b)} points="{points}"/>')
    out.append('</g><g class="docks">')
    for name in world.docks:
        p = world.posts[name]
        x, y = at(p.x, p.y).split(",")
        out.append(f'<rect class="dock" data-dock={quoteattr(name)} x="{float(x) - 0.18:.3f}" '
                   f'y="{float(y) - 0.18:.3f}" width="0.36" height="0.36" rx="0.05"/>')
    out.append('</g><g class="posts">')
    for p in world.posts.values():
        x, y = at(p.x, p.y).split(",")
        out.append(f'<g class="post" data-post={quoteattr(p.name)} tabindex="0">'
                   f'<circle cx="{x}" cy="{y}" r="0.1"/>'
                   f'<text x="{float(x) + 0.14:.3f}" y="{float(y) - 0.14:.3f}">{escape(p.name)}</text></g>')
    out.append('</g><g id="robots" class="robots"></g></svg>')
    return "\n".join(out)
