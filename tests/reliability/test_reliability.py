"""The reliability issue's probes (docs/reliability.md, "Hostile input"):
each a reproduction that failed before its fix.  Run by ctest with
CONCUR_CLI (the program) and PYTHONPATH (the module)."""

import json
import os
import select
import subprocess
import sys
from pathlib import Path

import pytest

CLI = os.environ["CONCUR_CLI"]
ROOT = Path(__file__).resolve().parents[2]
GOOD = (ROOT / "examples/data/paper_ellipsoid.jsonl").read_text().splitlines()[0]
# Magnitudes 1e100..1e303 in one grasp: CGAL CORE's double filter meets a
# divisor that is 0.0 in doubles (docs/reliability.md, "CGAL CORE").
CORE_WARNING = ('{"id":"cw","mu":1,"contacts":[{"position":[0,0,0],"normal":[0,1,1e303]},'
                '{"position":[0,0,1e300],"normal":[0,1,0]},{"position":[0,-1,0],"normal":[1,1,1e100]}]}')
# A working directory where nothing can be created, not even by root.
UNWRITABLE = "/proc"


def run(args, stdin="", cwd=None, **kw):
    return subprocess.run([CLI, *args], input=stdin, cwd=cwd, capture_output=True, text=True, timeout=600, **kw)


def lines(out):
    return [json.loads(l) for l in out.splitlines()]


# --- item 1: CGAL CORE writes ./Core_Diagnostics and exits when it cannot ---

def test_core_warning_writes_nothing_where_judge_runs(tmp_path):
    r = run(["judge", "-"], GOOD + "\n" + CORE_WARNING + "\n", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert [l["id"] for l in lines(r.stdout)] == ["a", "cw"]
    assert lines(r.stdout)[1]["polygon"]["kind"] == "polygon"
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("threads", ["1", "2"])
def test_core_warning_in_an_unwritable_directory_loses_no_line(threads, tmp_path):
    stream = GOOD + "\n" + CORE_WARNING + "\n" + GOOD.replace('"a"', '"a2"') + "\n"
    r = run(["judge", "--threads", threads, "-"], stream, cwd=UNWRITABLE)
    assert r.returncode == 0, r.stderr
    assert "CORE" not in r.stderr
    assert [l["id"] for l in lines(r.stdout)] == ["a", "cw", "a2"]
    # The same judgment as where CORE could have written its file.
    assert r.stdout == run(["judge", "--threads", threads, "-"], stream, cwd=tmp_path).stdout


def test_core_warning_in_draw_and_validate(tmp_path):
    src = tmp_path / "in.jsonl"
    src.write_text(CORE_WARNING + "\n")
    out = tmp_path / "svg"
    r = run(["draw", str(src), "--out", str(out)], cwd=UNWRITABLE)
    assert r.returncode == 0, r.stderr
    assert [p.name for p in out.iterdir()] == ["cw.svg"]
    verdicts = tmp_path / "v.jsonl"
    verdicts.write_text(run(["judge", str(src)]).stdout)
    r = run(["validate", str(src), str(verdicts)], cwd=UNWRITABLE)
    assert r.returncode == 0, r.stderr


def test_core_warning_in_a_python_host_keeps_the_process():
    code = ("import numpy as np, concur\n"
            "p = np.array([[[0,0,0],[0,0,1e300],[0,-1,0]]], dtype=float)\n"
            "n = np.array([[[0,1,1e303],[0,1,0],[1,1,1e100]]], dtype=float)\n"
            "try:\n    r = concur.judge_batch(p, n, 1.0)\n    print('exists', bool(r['exists'][0]))\n"
            "finally:\n    print('finally ran')\n")
    r = subprocess.run([sys.executable, "-c", code], cwd=UNWRITABLE, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split("\n")[:2] == ["exists True", "finally ran"]


def good_with(id_text):
    """GOOD with its id replaced by the JSON text `id_text`."""
    assert GOOD.count('"id": "a"') == 1
    return GOOD.replace('"id": "a"', '"id": ' + id_text)


# --- item 2: deep nesting overflowed the stack (id echo, error messages) ---

DEEP = 17000


@pytest.mark.parametrize("where", ["id", "ignored", "position"])
def test_deep_nesting_is_an_error_line_naming_the_limit(where):
    deep = "[" * DEEP + "]" * DEEP
    line = {"id": good_with(deep), "ignored": GOOD.replace('"mu"', '"x": ' + deep + ', "mu"'),
            "position": GOOD.replace('"position": [', '"position": [' + deep + ',', 1)}[where]
    for threads in ("1", "2"):
        r = run(["judge", "--threads", threads, "-"], GOOD + "\n" + line + "\n" + GOOD.replace('"a"', '"b"') + "\n")
        assert r.returncode == 1, r.stderr
        out = lines(r.stdout)
        assert [o["id"] for o in out] == ["a", None, "b"]
        assert "nested deeper than 64 levels" in out[1]["error"]


def test_the_nesting_limit_is_exactly_64():
    ok = "[" * 63 + "]" * 63  # the id at depth 2..64 inside the root object
    too_deep = "[" * 64 + "]" * 64
    out = lines(run(["judge", "-"], good_with(ok) + "\n" + good_with(too_deep).replace('"a"', '"b"') + "\n").stdout)
    assert out[0]["id"] == json.loads(ok) and "error" not in out[0]
    assert "nested deeper than 64" in out[1]["error"]


def test_deep_nesting_in_draw_validate_and_python(tmp_path):
    line = good_with("[" * DEEP + "]" * DEEP)
    src = tmp_path / "g.jsonl"
    src.write_text(line + "\n")
    r = run(["draw", str(src), "--out", str(tmp_path / "svg")])
    assert r.returncode == 1 and "nested deeper" in lines(r.stdout)[0]["error"]
    verdicts = tmp_path / "v.jsonl"
    verdicts.write_text('{"id":' + "[" * DEEP + "]" * DEEP + ',"criterion":true}\n')
    r = run(["validate", str(src), str(verdicts)])
    assert r.returncode == 2  # its one verdict line unreadable: nothing compared
    assert "nested deeper" in r.stdout
    code = "import sys, concur; print(concur.judge_line(sys.stdin.read()))"
    r = subprocess.run([sys.executable, "-c", code], input=line, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "nested deeper" in json.loads(r.stdout)["error"]


# --- item 4: many keys (duplicate-key check and id rebuild were quadratic) ---

def test_many_keys_in_an_ignored_field_and_in_an_id():
    many = "{" + ",".join(f'"k{i}":{i}' for i in range(300000)) + "}"
    dup = "{" + ",".join(f'"k{i}":{i}' for i in range(300000)) + ',"k7":0}'
    stream = GOOD.replace('"mu"', '"junk": ' + many + ', "mu"') + "\n" + good_with(many).replace('"k0"', '"j0"') + "\n" + \
        GOOD.replace('"mu"', '"junk": ' + dup + ', "mu"') + "\n"
    out = lines(run(["judge", "--fast", "-"], stream).stdout)
    assert out[0]["id"] == "a" and out[0]["exists"] is True
    assert len(out[1]["id"]) == 300000 and list(out[1]["id"])[:2] == ["j0", "k1"]  # key order kept
    assert out[2]["error"] == 'invalid JSON: duplicate key "k7"'


# --- item 7: ids keep their identity ---

def test_ids_are_echoed_as_written_and_never_merged():
    ids = ["1e400", "1e401", "1" + "0" * 399, "100000000000000000000001", "100000000000000000000002", "-0", "0",
           '{"b":1,"a":2}', "1.50", "1.5", '[1, 2.0,  {"x" : "y"}]', '"\\u00e9"']
    r = run(["judge", "--fast", "-"], "\n".join(good_with(i) for i in ids) + "\n")
    assert r.returncode == 0, r.stdout
    echoed = [l.split(',"exists"')[0][len('{"id":'):] for l in r.stdout.splitlines()]
    assert echoed == [i.replace(" ", "") if not i.startswith('"') else '"é"' for i in ids]


def test_a_repeat_is_still_found_whatever_the_spacing():
    r = run(["judge", "--fast", "-"], good_with("[1,2]") + "\n" + good_with("[ 1 , 2 ]") + "\n")
    assert r.returncode == 1
    assert "repeats the id of line 1" in lines(r.stdout)[1]["error"]


# --- item 10 and 11: validate with no verdicts, duplicate keys, library prefixes ---

def test_validate_with_no_verdict_at_all_is_not_clean(tmp_path):
    src = tmp_path / "g.jsonl"
    src.write_text(GOOD + "\n")
    for bad in ['{"id":"a","critrion":true}', '{"id":"a","criterion":null,"exists":null}', GOOD]:
        v = tmp_path / "v.jsonl"
        v.write_text(bad + "\n")
        r = run(["validate", str(src), str(v)])
        assert r.returncode == 2, bad  # no recognised verdict in the file: a usage error
        assert "has no recognised verdict" in r.stderr
        assert "no mismatches" not in r.stdout
        assert "no verdict" in r.stdout


def test_validate_refuses_duplicate_keys_without_the_library_prefix(tmp_path):
    src = tmp_path / "g.jsonl"
    src.write_text(GOOD + "\n")
    v = tmp_path / "v.jsonl"
    v.write_text('{"id":"a","criterion":true,"criterion":false}\n{"id":"b",\n')
    r = run(["validate", str(src), str(v)])
    assert r.returncode == 2  # neither line readable: nothing compared
    assert 'duplicate key "criterion"' in r.stdout
    assert "json.exception" not in r.stdout


@pytest.mark.parametrize("eps", ["nan", "NaN", "inf", "-1"])
def test_epsilon_must_be_a_finite_non_negative_number(eps):
    r = run(["judge", "--engine", "float", "--epsilon", eps, "-"], GOOD + "\n")
    assert r.returncode == 2
    assert "--epsilon" in r.stderr


# --- item 14: a NUL byte ended parsing ---

def test_a_nul_byte_is_an_error_wherever_it_is():
    for line in [GOOD + "\0GARBAGE", GOOD + "\0", GOOD[:-1] + "\0}"]:
        r = subprocess.run([CLI, "judge", "-"], input=(line + "\n").encode(), capture_output=True, timeout=600)
        out = json.loads(r.stdout)
        assert r.returncode == 1 and "NUL byte" in out["error"], out


# --- item 6: write errors were ignored (exit 0, or noticed only at the end) ---

def to_dev_full(args, stdin=""):
    with open("/dev/full", "w") as full:
        return subprocess.run([CLI, *args], input=stdin, stdout=full, stderr=subprocess.PIPE, text=True, timeout=600)


def test_a_full_disk_is_exit_status_3_naming_the_cause(tmp_path):
    src = tmp_path / "g.jsonl"
    src.write_text(GOOD + "\n")
    verdicts = tmp_path / "v.jsonl"
    verdicts.write_text(run(["judge", str(src)]).stdout)
    for args in (["judge", str(src)], ["judge", "--threads", "2", str(src)], ["draw", str(src), "--out", str(tmp_path / "d")],
                 ["validate", str(src), str(verdicts)], ["generate", "--count", "1"]):
        r = to_dev_full(args)
        assert r.returncode == 3, (args, r.stderr)
        assert "cannot write the output: No space left on device" in r.stderr, args


def test_a_closed_pipe_stops_judge_at_once():
    """With SIGPIPE ignored, the first failed write ends judge: it stops
    reading, so the writer of its input meets a broken pipe long before all
    of the input is sent (it used to judge everything, then exit 1)."""
    import signal
    p = subprocess.Popen([CLI, "judge", "--fast", "-"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, preexec_fn=lambda: signal.signal(signal.SIGPIPE, signal.SIG_IGN))
    p.stdout.close()
    sent, line = 0, (GOOD + "\n").encode()
    try:
        for sent in range(1, 200001):
            p.stdin.write(line)
    except BrokenPipeError:
        pass
    try:
        p.stdin.close()
    except BrokenPipeError:
        pass
    assert p.wait(timeout=600) == 3
    assert sent < 200000, "judge read all of its input after its output failed"
    assert b"cannot write the output: Broken pipe" in p.stderr.read()


# --- item 8: generate ---

def test_generate_refuses_a_negative_count():
    r = run(["generate", "--count", "-1"])
    assert r.returncode == 2
    assert "--count" in r.stderr


def test_generate_streams_its_grasps():
    """The first grasp comes out before the millionth is made."""
    p = subprocess.Popen([CLI, "generate", "--count", "100000000", "--kind", "random"], stdout=subprocess.PIPE, text=True)
    try:
        first = json.loads(p.stdout.readline())
        second = json.loads(p.stdout.readline())
    finally:
        p.kill()
        p.wait()
    assert first["id"] == "random-1-0" and second["id"] == "random-1-1"
    assert first == json.loads(run(["generate", "--count", "1", "--kind", "random"]).stdout)


# --- item 9: a line's answer waited for 32 KiB of input ---

@pytest.mark.parametrize("args", [["--threads", "1"], ["--threads", "2"], ["--fast"]])
def test_an_interactive_client_gets_each_answer_before_sending_more(args):
    p = subprocess.Popen([CLI, "judge", *args, "-"], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)
    try:
        for k in range(3):
            p.stdin.write(GOOD.replace('"a"', f'"q{k}"') + "\n")
            p.stdin.flush()
            # The input stays open: the answer must come without more input
            # (the guard only keeps a broken build from hanging the suite).
            assert select.select([p.stdout], [], [], 300)[0], "no answer while the input is open"
            assert json.loads(p.stdout.readline())["id"] == f"q{k}"
    finally:
        p.stdin.close()
        p.wait(timeout=600)
    assert p.returncode == 0


# --- item 13: draw's files ---

def test_draw_replaces_a_planted_symlink_instead_of_following_it(tmp_path):
    src = tmp_path / "g.jsonl"
    src.write_text(GOOD + "\n")
    out = tmp_path / "svg"
    out.mkdir()
    target = tmp_path / "precious.txt"
    target.write_text("keep me")
    (out / "a.svg").symlink_to(target)
    r = run(["draw", str(src), "--out", str(out)])
    assert r.returncode == 0, r.stderr
    assert target.read_text() == "keep me"
    assert not (out / "a.svg").is_symlink() and (out / "a.svg").read_text().startswith("<?xml")
    assert sorted(p.name for p in out.iterdir()) == ["a.svg"]  # no temporary file left


def test_draw_into_a_directory_that_refuses_files_leaves_none_and_says_why(tmp_path):
    """/proc refuses new files even to root: the error line names the file,
    the step that failed and errno's text."""
    src = tmp_path / "g.jsonl"
    src.write_text(GOOD + "\n")
    r = run(["draw", str(src), "--out", "/proc"])
    assert r.returncode == 1
    err = lines(r.stdout)[0]["error"]
    assert err.startswith("cannot write /proc/a.svg (create): ") and len(err) > len("cannot write /proc/a.svg (create): ")


def test_draw_titles_are_well_formed_xml_for_any_id(tmp_path):
    import xml.dom.minidom
    src = tmp_path / "g.jsonl"
    src.write_text(good_with('"x\\uFFFEy\\uFFFFz<&>"') + "\n")
    out = tmp_path / "svg"
    r = run(["draw", str(src), "--out", str(out)])
    assert r.returncode == 0, r.stderr
    svg = next(out.iterdir()).read_text()
    xml.dom.minidom.parseString(svg.encode())  # raises on a character XML does not allow
    assert "x\ufffdy\ufffdz&lt;&amp;&gt;" in svg


# --- item 12 (part): concur.draw in a host with a decimal-comma locale ---

def test_python_draw_ignores_the_host_locale(tmp_path):
    loc = tmp_path / "locales"
    loc.mkdir()
    made = subprocess.run(["localedef", "-i", "de_DE", "-f", "UTF-8", str(loc / "de_DE.UTF-8")], capture_output=True)
    if made.returncode not in (0, 1) or not (loc / "de_DE.UTF-8").exists():
        pytest.skip("localedef cannot build de_DE here")
    code = ("import json, locale, sys, concur\n"
            "g = json.loads(sys.stdin.read())\n"
            "plain = concur.draw(g)\n"
            "locale.setlocale(locale.LC_ALL, 'de_DE.UTF-8')\n"
            "assert locale.localeconv()['decimal_point'] == ','\n"
            "print(concur.draw(g) == plain)\n")
    env = dict(os.environ, LOCPATH=str(loc))
    r = subprocess.run([sys.executable, "-c", code], input=GOOD, capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "True"


# --- item 3: widely mixed exponents took minutes a line ---

def number_line(idx, numbers):
    it = iter(numbers)
    c = ",".join('{"position":[%s,%s,%s],"normal":[%s,%s,%s]}' % tuple(next(it) for _ in range(6)) for _ in range(3))
    return '{"id":"%s","mu":%s,"contacts":[%s]}' % (idx, next(it), c)


def test_a_number_beyond_1536_bits_is_an_error_naming_it():
    import random
    rng = random.Random(3)
    mixed = [f"{rng.randint(1, 9)}.{rng.randint(0, 10**12)}e{rng.randint(-25000, 25000)}" for _ in range(19)]
    # 2^1536 has 463 digits: 10^462 fits, 10^463 does not; 1e400 (a classic
    # beyond binary64) is exact.
    fits = ["1"] * 19
    fits[5] = "1e462"
    over = list(fits)
    over[5] = "1e463"
    denominator = list(fits)
    denominator[18] = "1e-463"  # mu
    stream = "\n".join([number_line("mixed", mixed), number_line("fits", fits), number_line("over", over),
                        number_line("den", denominator)]) + "\n"
    for args in (["judge"], ["judge", "--fast"]):
        out = lines(run([*args, "-"], stream).stdout)
        assert "beyond concur's limit of 1536 bits per number" in out[0]["error"]
        assert "error" not in out[1] or "bits" not in out[1]["error"], out[1]
        assert out[2]["error"].startswith("contacts[0].normal[2]: a number of 1539 bits")
        assert out[3]["error"].startswith("mu: a number of 1539 bits")


# --- item 12: the Python module's input checks ---

def python(code, stdin=""):
    r = subprocess.run([sys.executable, "-c", "import json, fractions, numpy as np, concur\n" + code], input=stdin,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return r.stdout.strip().splitlines()


PY_GRASP = "g = json.loads(input())\ndef with_pos(v):\n    h = json.loads(json.dumps(g)); h['contacts'][0]['position'] = v; return h\n" \
           "def error(f):\n    try:\n        f()\n    except Exception as e:\n        return type(e).__name__ + ': ' + str(e)\n    return 'no error'\n"


def test_python_refuses_what_is_not_a_grasp_naming_the_field():
    out = python(PY_GRASP + "\n".join([
        "print(error(lambda: concur.judge(None)))",
        "print(error(lambda: concur.draw(None)))",
        "print(error(lambda: concur.judge(with_pos(np.zeros((3, 3))))))",
        "print(error(lambda: concur.judge(with_pos(b'abc'))))",
        "print(error(lambda: concur.judge(with_pos(bytearray(b'abc')))))",
        "print(error(lambda: concur.judge(with_pos([10**5000, 0, 0]))))",
        "print(error(lambda: concur.judge(with_pos([1+2j, 0, 0]))))",
        "print(error(lambda: concur.judge(with_pos([np.complex128(1), 0, 0]))))",
        "print(error(lambda: concur.judge(with_pos([np.longdouble('inf'), 0, 0]))))",
        "print(error(lambda: concur.judge_batch(np.zeros((1, 3, 3)), np.zeros((1, 3, 3)), None)))",
        "print(error(lambda: concur.judge_batch(np.zeros((1, 3, 3)) + 1j, np.zeros((1, 3, 3)), 1.0)))",
        "print(error(lambda: concur.judge_batch(np.zeros((1, 3, 3)), np.zeros((1, 3, 3)), np.array([1 + 1j]))))",
    ]), GOOD)
    assert out == [
        "TypeError: grasp: expected a dict (the JSON contract's record), got None",
        "TypeError: grasp: expected a dict (the JSON contract's record), got None",
        "ValueError: contacts[0].position[0]: expected a number, got an array of shape (3,)",
        "ValueError: contacts[0].position: expected 3 numbers, got b'abc'",
        "ValueError: contacts[0].position: expected 3 numbers, got bytearray(b'abc')",
        "ValueError: contacts[0].position[0]: a number of 16610 bits, beyond concur's limit of 1536 bits per number",
        "ValueError: contacts[0].position[0]: expected a number, got (1+2j)",
        "ValueError: contacts[0].position[0]: expected a real number, got (1+0j)",
        "ValueError: contacts[0].position[0]: value must be finite, got inf",
        "TypeError: mu: expected an array of numbers, got None",
        "TypeError: positions: expected real numbers, got complex values",
        "TypeError: mu: expected real numbers, got complex values",
    ]


def test_python_takes_a_longdouble_exactly():
    """A negative mu's message shows the exact rational: for 1/3 in long
    double it is the long double's own ratio, not the nearest binary64's."""
    out = python(PY_GRASP + "\n".join([
        "x = -np.longdouble(1) / 3",
        "g['mu'] = x",
        "print(error(lambda: concur.judge(g)))",
        "print(fractions.Fraction(*x.as_integer_ratio()))",
        "print(fractions.Fraction(*float(x).as_integer_ratio()))",
    ]), GOOD)
    message, exact, rounded = out
    if exact == rounded:
        pytest.skip("long double is binary64 on this machine")
    assert message == "ValueError: mu: friction coefficient must be >= 0, got " + exact


# --- item 5: memory ~40x a long line, times the threads ---

def peak_rss_mb(args, stdin_path):
    """Peak resident memory of one concur run, in MB (measured by a fresh
    intermediate process, whose children are only this run)."""
    code = ("import resource, subprocess, sys\n"
            "with open(sys.argv[1], 'rb') as f:\n"
            "    r = subprocess.run(sys.argv[2:], stdin=f, stdout=subprocess.PIPE)\n"
            "sys.stdout.write(r.stdout.decode())\n"
            "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024)\n")
    r = subprocess.run([sys.executable, "-c", code, str(stdin_path), CLI, *args], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    *out, peak = r.stdout.splitlines()
    return [json.loads(l) for l in out], float(peak)


def long_line(tag, nbytes):
    return good_with(f'"{tag}"').replace('"mu"', '"junk": [' + ",".join(["1"] * (nbytes // 2)) + '], "mu"')


def test_long_lines_cost_a_small_multiple_of_their_size_whatever_the_threads(tmp_path):
    src = tmp_path / "long.jsonl"
    src.write_text("\n".join(long_line(f"m{k}", 12_500_000) for k in range(4)) + "\n")
    peaks = {}
    for threads in ("1", "4"):
        out, peaks[threads] = peak_rss_mb(["judge", "--fast", "--threads", threads, "-"], src)
        assert [o["id"] for o in out] == ["m0", "m1", "m2", "m3"] and all("error" not in o for o in out)
    # Before: 650 MB with one thread, 2,180 MB with four.  Now about 90 and 120.
    assert peaks["1"] < 300 and peaks["4"] < 300, peaks


def test_a_line_beyond_the_limit_is_an_error_line_and_never_held(tmp_path):
    src = tmp_path / "huge.jsonl"
    src.write_text(GOOD + "\n" + long_line("big", 100_000_000) + "\n" + good_with('"b"') + "\n")
    out, peak = peak_rss_mb(["judge", "--fast", "--threads", "2", "-"], src)
    assert [o["id"] for o in out] == ["a", None, "b"]
    assert out[1]["error"].startswith("line of 1000") and "longer than the limit of 16777216 bytes: not read" in out[1]["error"]
    assert peak < 150, peak  # the line is 100 MB; before, 4.2 GB
    assert len(GOOD) < 1000
    out, _ = peak_rss_mb(["judge", "--fast", "--max-line-bytes", "1000", "-"], src)
    assert [o.get("error", "")[:8] for o in out] == ["", "line of ", ""]
    assert out[1]["error"].endswith("longer than the limit of 1000 bytes: not read")
