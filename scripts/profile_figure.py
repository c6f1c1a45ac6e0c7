#!/usr/bin/env python3
"""Draws a friction profile (`concur profile` output, one line) as an SVG:
mu on a logarithmic axis, one band per verdict (criterion, polygon
2-dimensional, force closure), true dark, false light, every breakpoint
marked with its certified decimal.

    concur profile --digits 6 grasp.jsonl | scripts/profile_figure.py > profile.svg

docs/img/profile-a.svg is the paper's configuration (a); tests/critical
redraws it and fails when the committed picture is stale."""

import json
import math
import sys
from fractions import Fraction


def figure(profile, title):
    points = profile["breakpoints"]
    finite = [Fraction(p["decimal"]) for p in points if p["decimal"] not in ("0", "inf")]
    lo = math.floor(math.log10(min(finite))) if finite else -3
    hi = math.ceil(math.log10(max(finite))) + 1 if finite else 1
    width, left, right, row, top = 760, 150, 20, 34, 52
    scale = (width - left - right) / (hi - lo)

    def x(value):
        if value == "0":
            return left
        if value == "inf":
            return width - right
        return left + (math.log10(Fraction(value)) - lo) * scale

    rows = [("criterion (Step 4)", lambda v: v["criterion"]),
            ("polygon 2-dimensional", lambda v: v["polygon_kind"] == "polygon"),
            ("force closure", lambda v: v["force_closure"])]
    marks = [p for p in points if p["decimal"] not in ("0", "inf")]
    height = top + row * len(rows) + 64 + 16 * len(marks)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">',
           f'<rect width="{width}" height="{height}" fill="white"/>',
           f'<text x="{left}" y="20" font-size="14">{title}</text>']
    for r, (name, verdict) in enumerate(rows):
        y = top + r * row
        out.append(f'<text x="{left - 8}" y="{y + row / 2 + 4}" text-anchor="end">{name}</text>')
        for k, piece in enumerate(profile["pieces"]):
            a = x(points[piece["from"]]["decimal"])
            b = x(points[piece["to"]]["decimal"]) if piece["to"] is not None else width - right
            fill = "#2b6cb0" if verdict(piece["verdicts"]) else "#e2e8f0"
            out.append(f'<rect x="{a:.2f}" y="{y + 4}" width="{max(b - a, 0.5):.2f}" height="{row - 8}" fill="{fill}"/>')
    axis = top + row * len(rows) + 6
    out.append(f'<line x1="{left}" y1="{axis}" x2="{width - right}" y2="{axis}" stroke="black"/>')
    for e in range(lo, hi + 1):
        px = left + (e - lo) * scale
        out.append(f'<line x1="{px:.2f}" y1="{axis}" x2="{px:.2f}" y2="{axis + 5}" stroke="black"/>')
        out.append(f'<text x="{px:.2f}" y="{axis + 18}" text-anchor="middle">1e{e}</text>')
    for k, p in enumerate(marks, start=1):
        px = x(p["decimal"])
        out.append(f'<line x1="{px:.2f}" y1="{top}" x2="{px:.2f}" y2="{axis}" stroke="#c53030" '
                   f'stroke-dasharray="3,2"/>')
        out.append(f'<text x="{px:.2f}" y="{top - 6 - 12 * (k % 2)}" text-anchor="middle" fill="#c53030">{k}</text>')
    out.append(f'<text x="{left}" y="{axis + 40}">mu (log scale); dark: true, light: false; '
               f'dashed: the exact breakpoints</text>')
    for k, p in enumerate(marks, start=1):
        events = ", ".join(e["event"] + " " + "".join(map(str, e["contacts"])) for e in p["events"])
        kind = "rational" if p["mu"] is not None else "algebraic, degree " + str(len(p["polynomial"]) - 1) + " in mu^2"
        out.append(f'<text x="{left}" y="{axis + 40 + 16 * k}" fill="#c53030">{k}: mu = {p["decimal"]} '
                   f'({kind}; {events})</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main():
    line = sys.stdin.readline()
    profile = json.loads(line)
    title = f"Friction profile of {profile['id']}"
    sys.stdout.write(figure(profile, title))


if __name__ == "__main__":
    main()
