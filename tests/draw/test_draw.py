"""`concur draw`: the pictures, parsed as XML, rendered by librsvg, and checked
against hand-derived geometry and against `concur judge` on the same lines.

Run by ctest (draw_pictures) with CONCUR_CLI and CONCUR_SOURCE set.
"""
import json
import math
import re
import os
import subprocess
import xml.etree.ElementTree as ET
from fractions import Fraction
from pathlib import Path

import pytest
from PIL import Image

CLI = os.environ["CONCUR_CLI"]
SOURCE = Path(os.environ["CONCUR_SOURCE"])
CASES = SOURCE / "tests" / "data" / "draw_cases.jsonl"
DOCS = SOURCE / "docs" / "img" / "grasps.jsonl"
SVG = "{http://www.w3.org/2000/svg}"


def run(*args, stdin=None):
    return subprocess.run([CLI, *args], input=stdin, capture_output=True, text=True)


def draw(path, out):
    r = run("draw", str(path), "--out", str(out))
    return r, [json.loads(l) for l in r.stdout.splitlines()]


def judge(path):
    return [json.loads(l) for l in run("judge", str(path)).stdout.splitlines()]


class Picture:
    """An SVG written by concur draw, with pixel <-> object-plane maps.

    Every grasp here lies in z = 0 with K = +z, so the picture's axes are the
    object's x and y (y up).  The map is fitted on apexes C1 and C2 alone."""

    def __init__(self, file, grasp):
        self.root = ET.parse(file).getroot()
        self.grasp = grasp
        apex = {int(e.get("data-contact")): (float(e.get("cx")), float(e.get("cy"))) for e in self.all("circle", "apex")}
        self.apex_px = apex
        (x1, y1), (x2, y2) = (float(v) for v in grasp["contacts"][0]["position"][:2]), (
            float(v) for v in grasp["contacts"][1]["position"][:2])
        self.scale = math.dist(apex[1], apex[2]) / math.hypot(x2 - x1, y2 - y1)
        self.origin = (apex[1][0] - self.scale * x1, apex[1][1] + self.scale * y1)

    def all(self, tag, cls=None):
        return [e for e in self.root.iter(SVG + tag) if cls is None or cls in e.get("class", "").split()]

    def classed(self, cls):
        return [e for e in self.root.iter() if cls in e.get("class", "").split()]

    def to_object(self, px, py):
        return ((px - self.origin[0]) / self.scale, (self.origin[1] - py) / self.scale)

    def points(self, element):
        return [self.to_object(*map(float, p.split(","))) for p in element.get("points").split()]

    def circle(self, element):
        return self.to_object(float(element.get("cx")), float(element.get("cy")))

    def line(self, element):
        return (self.to_object(float(element.get("x1")), float(element.get("y1"))),
                self.to_object(float(element.get("x2")), float(element.get("y2"))))

    def text(self, cls):
        return "".join(self.classed(cls)[0].itertext())


def close(p, q, tol):
    return math.dist(p, q) <= tol


@pytest.fixture(scope="module")
def drawn(tmp_path_factory):
    out = tmp_path_factory.mktemp("pictures")
    pictures = {}
    for path in (DOCS, CASES):
        result, lines = draw(path, out)
        grasps = [json.loads(l) for l in path.read_text().splitlines()]
        for grasp, line, judged in zip(grasps, lines, judge(path)):
            if "svg" in line:
                pictures.setdefault(line["id"], (Picture(line["svg"], grasp), judged, line["svg"]))
    return pictures


def test_one_output_line_per_input_line_and_safe_file_names(tmp_path):
    result, lines = draw(CASES, tmp_path)
    n = len(CASES.read_text().splitlines())
    assert len(lines) == n
    assert result.returncode == 1  # one line cannot be judged
    bad = [l for l in lines if "error" in l]
    assert len(bad) == 1 and bad[0]["id"] == "bad" and "contacts[0].normal" in bad[0]["error"]
    files = sorted(p.name for p in tmp_path.iterdir())
    assert len(files) == n - 1
    assert "a_.._x_y.svg" in files  # '/' and ' ' replaced: nothing written outside --out
    assert "point.svg" in files and "point-line-7.svg" in files  # a repeated id keeps both pictures
    for l in lines:
        if "svg" in l:
            assert Path(l["svg"]).parent == tmp_path


def test_usage_errors():
    assert run("draw", str(CASES)).returncode == 2  # --out is required
    assert run("draw", "/nonexistent/file", "--out", "/tmp").returncode == 2


def test_elements_match_the_judgment(drawn):
    assert len(drawn) == 10  # the repeated id is the same grasp
    for name, (pic, j, _) in drawn.items():
        counts = {"inside": 0, "boundary": 0, "outside": 0}
        for perm in j["criterion"]["permutations"]:
            for k in counts:
                counts[k] += perm[k]
        # Every point of every P_ij is drawn, or counted in the legend as
        # beyond the view (with the vertices of T and the witness meeting
        # point, whose coordinates the judgment gives).
        frame = pic.classed("frame")[0]
        x0, y0 = float(frame.get("x")), float(frame.get("y"))
        (ax, ay), (bx, by) = (pic.to_object(x0, y0 + float(frame.get("height"))),
                              pic.to_object(x0 + float(frame.get("width")), y0))

        def outside(p):
            return not (ax - 1e-9 <= p[0] <= bx + 1e-9 and ay - 1e-9 <= p[1] <= by + 1e-9)

        legend = " ".join("".join(e.itertext()) for e in pic.classed("legend"))
        match = re.search(r"(\d+) points? beyond the view", legend)
        beyond = int(match.group(1)) if match else 0
        beyond -= sum(outside(v) for v in j["polygon"]["vertices"])
        if j["internal_force"] and j["internal_force"]["point"]:
            beyond -= outside(j["internal_force"]["point"])
        drawn_markers = sum(len(pic.classed(k)) for k in counts)
        assert drawn_markers + beyond == sum(counts.values()), name
        for k, n in counts.items():
            assert len(pic.classed(k)) <= n, (name, k)
            if beyond == 0:
                assert len(pic.classed(k)) == n, (name, k)
        kind = j["polygon"]["kind"]
        concurrent = pic.classed("concurrent")
        expected_tag = {"empty": None, "point": "circle", "segment": "line", "polygon": "polygon"}[kind]
        assert [e.tag for e in concurrent] == ([] if expected_tag is None else [SVG + expected_tag]), name
        assert bool(pic.classed("equilibrium")) == (j["equilibrium_polygon"]["kind"] != "empty"), name
        assert len(pic.classed("force")) == (3 if j["force_closure"] else 0), name
        assert len(pic.classed("sector")) == sum(s["exists"] for s in j["sectors"]), name
        title = pic.text("title")
        assert ("does not exist" in title) == (not j["exists"]), name
        assert ("DISAGREES" in pic.text("verdicts")) == (not j["cross_check"]["agree"]), name
        assert ("force closure yes" in pic.text("verdicts")) == j["force_closure"], name
        # The apex C3 lands where the map fitted on C1 and C2 says: the picture
        # is a similarity image of the plane, counter-clockwise about K.
        c3 = [float(v) for v in pic.grasp["contacts"][2]["position"][:2]]
        assert close(pic.to_object(*pic.apex_px[3]), c3, 0.02 * max(1.0, math.hypot(*c3))), name


def test_bounded_polygon_vertices_are_the_judgments(drawn):
    for name in ("a", "boundary-345"):
        pic, j, _ = drawn[name]
        drawn_vertices = [pic.circle(e) for e in pic.classed("vertex")]
        filled = pic.points(pic.classed("concurrent")[0])
        assert len(drawn_vertices) == len(filled) == len(j["polygon"]["vertices"])
        for v in j["polygon"]["vertices"]:
            assert any(close(v[:2], d, 1e-3) for d in drawn_vertices), (name, v)
            assert any(close(v[:2], d, 1e-3) for d in filled), (name, v)


def test_hand_derived_geometry(drawn):
    # 3-4-5: the sector boundaries run along the edges, so T is the contact
    # triangle and all nine points of the P_ij lie on boundaries.
    pic, _, _ = drawn["boundary-345"]
    t = pic.points(pic.classed("concurrent")[0])
    for corner in ((0, 0), (6, 0), (3, 4)):
        assert any(close(corner, p, 1e-3) for p in t)
    assert len(pic.classed("boundary")) == 9
    # T = {y >= max(|x|, |x - 4|, 1 + |x - 2|)}: unbounded, lowest point (2, 2).
    pic, _, _ = drawn["outside"]
    assert [pic.circle(e) for e in pic.classed("vertex")] == pytest.approx([(2, 2)], abs=1e-3)
    for x, y in pic.points(pic.classed("concurrent")[0]):
        assert y >= max(abs(x), abs(x - 4), 1 + abs(x - 2)) - 1e-3
    # Point: T = {(0, 1)} = C3.  Segment: the edge from (1, 0) to (0, 1).
    pic, _, _ = drawn["point"]
    assert pic.circle(pic.classed("concurrent")[0]) == pytest.approx((0, 1), abs=1e-3)
    pic, _, _ = drawn["segment"]
    ends = sorted(pic.line(pic.classed("concurrent")[0]))
    assert ends[0] == pytest.approx((0, 1), abs=1e-3) and ends[1] == pytest.approx((1, 0), abs=1e-3)
    # Ray: from (3, 3) along (1, 1).
    pic, _, _ = drawn["ray"]
    (ax, ay), (bx, by) = pic.line(pic.classed("concurrent")[0])
    assert (ax, ay) == pytest.approx((3, 3), abs=1e-3)
    assert (bx - ax) / math.hypot(bx - ax, by - ay) == pytest.approx(math.sqrt(0.5), abs=1e-4)
    assert (by - ay) / math.hypot(bx - ax, by - ay) == pytest.approx(math.sqrt(0.5), abs=1e-4)
    # Tangent: the plane touches S1's cone along +y only; no sector, no criterion.
    pic, _, _ = drawn["tangent"]
    ray = [e for e in pic.classed("tangent") if e.get("data-contact") == "1"]
    assert len(ray) == 1
    (ax, ay), (bx, by) = pic.line(ray[0])
    assert (ax, ay) == pytest.approx((0, 0), abs=1e-3)
    assert bx == pytest.approx(0, abs=1e-3) and by > 1
    assert not [e for e in pic.classed("sector") if e.get("data-contact") == "1"]
    assert not pic.classed("pij")


def test_points_beyond_the_view_are_counted_not_drawn(drawn):
    # P_12's crossing of L1+ and L2+ is at (-100, 100): far beyond a triangle
    # of diameter 1.1.  (The witness's lines of action meet at (0.50, 2.12)
    # now, in view: the printed witness is the normalised-rows one, whose
    # meeting point the picture shows when it is in view, see below.)
    pic, j, _ = drawn["far"]
    assert "beyond the view" in " ".join("".join(e.itertext()) for e in pic.classed("legend"))
    point = j["internal_force"]["point"]
    if abs(point[0]) > 100 or abs(point[1]) > 100:
        assert not pic.classed("meet")
    assert len(pic.classed("pij")) < sum(p["inside"] + p["boundary"] + p["outside"] for p in j["criterion"]["permutations"])
    for e in pic.root.iter():
        for attr in ("cx", "cy", "x1", "y1", "x2", "y2"):
            if e.get(attr) is not None:
                assert abs(float(e.get(attr))) < 1e7


def test_witness_lines_meet_at_the_drawn_point(drawn):
    for name in ("a", "bending"):
        pic, j, _ = drawn[name]
        meet = pic.circle(pic.classed("meet")[0])
        assert close(meet, j["internal_force"]["point"][:2], 1e-2), name
        for action in pic.classed("action"):
            (ax, ay), (bx, by) = pic.line(action)
            dist = abs((bx - ax) * (meet[1] - ay) - (by - ay) * (meet[0] - ax)) / math.hypot(bx - ax, by - ay)
            assert dist < 1e-2, name
        for force, f in zip(sorted(pic.classed("force"), key=lambda e: e.get("data-contact")), j["internal_force"]["forces"]):
            (ax, ay), (bx, by) = pic.line(force)
            assert math.atan2(by - ay, bx - ax) == pytest.approx(math.atan2(f[1], f[0]), abs=1e-3), name


def scaled(grasp, exponent):
    g = json.loads(json.dumps(grasp))
    g["id"] = "scaled"
    factor = Fraction(2) ** exponent
    for c in g["contacts"]:
        c["position"] = [str(Fraction(v) * factor) for v in c["position"]]
        c["normal"] = [str(Fraction(v) * factor) for v in c["normal"]]
    return g


@pytest.mark.parametrize("exponent", [500, -500])
def test_magnitudes_change_nothing_drawn(drawn, tmp_path, exponent):
    pic, _, file = drawn["a"]
    source = tmp_path / "scaled.jsonl"
    source.write_text(json.dumps(scaled(pic.grasp, exponent)) + "\n")
    _, lines = draw(source, tmp_path)
    other = ET.parse(lines[0]["svg"]).getroot()
    mine = ET.parse(file).getroot()

    def geometry(root):
        return [(e.tag, e.get("class"), e.get("points"), e.get("cx"), e.get("cy"), e.get("x1"), e.get("y2"))
                for e in root.iter() if e.get("class") in ("concurrent", "vertex", "apex", "equilibrium", "force")
                or (e.get("class") or "").startswith("pij")]

    assert geometry(other) == geometry(mine)


def magenta(px):
    r, g, b = px[:3]
    return r > 170 and g < 110 and 80 < b < 170


@pytest.fixture(scope="module")
def rendered(drawn, tmp_path_factory):
    out = tmp_path_factory.mktemp("png")
    images = {}
    for name, (_, _, file) in drawn.items():
        png = out / (Path(file).stem + ".png")
        subprocess.run(["rsvg-convert", file, "-o", str(png)], check=True)
        images[name] = Image.open(png).convert("RGB")
    return images


def test_rendered_pictures_show_the_polygon(drawn, rendered):
    for name, image in rendered.items():
        pic, j, _ = drawn[name]
        assert image.size == (int(pic.root.get("width")), int(pic.root.get("height")))
        pixels = list(image.getdata())
        non_white = sum(1 for p in pixels if p != (255, 255, 255))
        assert non_white > 0.05 * len(pixels), name  # not blank
        assert len(set(pixels)) > 50, name  # lines, fills, text: many colours
        frame = pic.classed("frame")[0]  # the plot; the legend's swatch is magenta too
        x0, y0 = int(float(frame.get("x"))), int(float(frame.get("y")))
        x1, y1 = x0 + int(float(frame.get("width"))), y0 + int(float(frame.get("height")))
        fill = sum(1 for y in range(y0, y1) for x in range(x0, x1) if magenta(image.getpixel((x, y))))
        kind = j["polygon"]["kind"]
        if kind == "empty":
            assert fill == 0, name
        elif kind == "polygon":
            assert fill > 2000, name
        else:
            assert fill > 30, name


def test_docs_pictures_are_current(tmp_path):
    _, lines = draw(DOCS, tmp_path)
    assert lines
    for l in lines:
        committed = SOURCE / "docs" / "img" / Path(l["svg"]).name
        assert committed.exists(), f"{committed.name} is missing: run concur draw docs/img/grasps.jsonl --out docs/img"
        assert committed.read_text() == Path(l["svg"]).read_text(), (
            f"{committed.name} is stale: run concur draw docs/img/grasps.jsonl --out docs/img")


def test_pyramid_sectors_are_drawn_and_named(tmp_path):
    # A 4-edge pyramid whose wedge is (3,1)-(1,3) at contact 1, and one the
    # plane touches along an edge (tangent: drawn as its one ray).
    base = {"mu": "1/2", "contacts": [
        {"position": [0, 0, 0], "normal": [1, 1, 0], "edges": [[2, 2, 1], [2, 2, -1], [3, 1, 0], [1, 3, 0]]},
        {"position": [4, 0, 0], "normal": [-1, 1, 0]},
        {"position": [2, 3, 0], "normal": [0, -1, 0]}]}
    touching = json.loads(json.dumps(base))
    touching["contacts"][0]["edges"] = [[1, 1, 1], [2, 1, 0], [1, 2, 1], [1, 1, 2]]
    src = tmp_path / "in.jsonl"
    src.write_text(json.dumps(dict(base, id="wedge")) + "\n" + json.dumps(dict(touching, id="touch")) + "\n")
    out = tmp_path / "pics"
    result, lines = draw(src, out)
    assert result.returncode == 0 and [l["id"] for l in lines] == ["wedge", "touch"]
    wedge = (out / "wedge.svg").read_text()
    assert "S1: ψ = 26.57°  (4-edge pyramid; cone ψ = 26.57°)" in wedge
    assert "S2: ψ = 26.57°  (α = 26.57°" in wedge  # the circular contact beside it is unchanged
    touch = (out / "touch.svg").read_text()
    assert "S1 tangent: the plane touches the 4-edge pyramid" in touch
    assert 'class="ray tangent" data-contact="1"' in touch


def test_no_forces_drawn_where_none_are_printed(tmp_path):
    # Where force closure holds but no triple of doubles lies strictly inside
    # the cones (`forces` null), the picture draws no forces and no lines of
    # action (it drew the failed candidate's, or zero-length lines), and says
    # why; where forces are printed, three of each are drawn.
    src = tmp_path / "g.jsonl"
    src.write_text(run("generate", "--kind", "degenerate", "--count", "150", "--seed", "1").stdout)
    judged = [json.loads(l) for l in run("judge", "--as-double", str(src)).stdout.splitlines()]
    out = tmp_path / "svg"
    lines = [json.loads(l) for l in run("draw", "--as-double", str(src), "--out", str(out)).stdout.splitlines()]
    none = printed = 0
    for j, d in zip(judged, lines):
        if not j.get("force_closure"):
            continue
        root = ET.parse(d["svg"]).getroot()
        classes = [e.get("class", "") for e in root.iter()]
        text = " ".join(t.text or "" for t in root.iter(SVG + "text"))
        if j["internal_force"]["forces"] is None:
            none += 1
            assert "action" not in classes and "force" not in classes, d["svg"]
            assert "no witness in doubles" in text
        else:
            printed += 1
            assert classes.count("action") == 3 and classes.count("force") == 3
    assert none >= 3 and printed >= 10
