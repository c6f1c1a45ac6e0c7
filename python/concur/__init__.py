"""concur: exact, certified judgments of three-finger grasps with frictional
point contacts (the C++ library's Python face).

Every decision (sector existence, the paper's criterion, the polygon's kind,
force closure) is exact: a double interval filter first, exact GMP arithmetic
when it cannot decide.  Numbers are taken exactly: a Python float is its exact
binary value (0.1 is 3602879701896397 / 2**55), an int or a
fractions.Fraction is itself, a str holds an integer, a decimal ("0.1" is
1/10) or "p/q".  Doubles in results are labelled approximations.
"""

import json
import os

def _import_core():
    """The C++ module, or an ImportError that says which interpreter it was
    built for when this one cannot load it."""
    try:
        from . import _concur as core
        return core
    except ImportError as e:
        import glob
        import os
        import sys

        here = os.path.dirname(os.path.abspath(__file__))
        built = sorted(os.path.basename(f) for f in glob.glob(os.path.join(here, "_concur*")))
        mine = sys.implementation.cache_tag
        if built and not any(mine in b for b in built):
            raise ImportError(
                f"concur's C++ module was built for another Python ({', '.join(built)}); this is "
                f"{sys.executable} ({mine}): build concur with this interpreter "
                f"(cmake -DPYTHON_EXECUTABLE={sys.executable}) or run the one it was built for") from e
        raise


_concur = _import_core()

__all__ = ["judge", "judge_line", "judge_file_range", "judge_batch", "draw", "critical_mu", "profile", "critical_mu_batch",
           "probability_force_closure", "KIND_NAMES", "TIE_NAMES", "__version__"]

#: The library's version (one source: CMakeLists.txt's project(VERSION)).
__version__ = _concur.__version__

#: polygon_kind / equilibrium_kind codes of judge_batch.
KIND_NAMES = {-1: "error", 0: "empty", 1: "point", 2: "segment", 3: "polygon"}

#: tie_criterion / tie_polygon / tie_force_closure codes of judge_batch.
TIE_NAMES = {-1: "error", 0: "none", 1: "near", 2: "exact"}


def judge(grasp, outward_normals=False, certificate=False):
    """Judge one grasp, given as the JSON contract's dict.

    ``grasp`` is ``{"id": any, "mu": NUM, "contacts": [{"position": [x, y, z],
    "normal": [x, y, z], "mu": NUM (optional), "edges": [[x, y, z], ...]
    (optional: a pyramid cone, docs/pyramids.md)} x 3]}`` with NUM a float,
    int, Fraction or str; normals point into the object, or out of it with
    ``outward_normals=True`` (each is then negated, exactly, with the edges).

    Returns the contract's dict (docs/cli.md): ``id``; ``exists`` (the paper's
    "the polygon exists", exact); ``sectors`` (``exists``, ``tangent`` exact;
    ``delta_deg``, ``half_angle_deg`` faithfully rounded); ``criterion``
    (``verdict``, ``failed_step``, ``permutations`` with ``i, j, k, inside,
    boundary, outside, satisfied``, exact); ``polygon`` and
    ``equilibrium_polygon`` (``kind``, ``bounded`` exact; ``area``,
    ``vertices`` approximations); ``cross_check`` (``agree``, ``reason``);
    ``force_closure`` (exact); ``internal_force`` (a witness, or None).
    ``certificate=True`` adds ``certificate``, an exact certificate of the
    force-closure verdict in rationals ("p/q" strings) that anyone can check
    without concur (``judge --certificate``, docs/certificates.md;
    examples/verify_certificate.py checks it).

    Raises ValueError, with the C++ message naming the field, for bad input.
    """
    _expect_dict(grasp)
    out = {"id": grasp.get("id")}
    out.update(json.loads(_concur.judge_json(grasp, bool(outward_normals), bool(certificate))))
    return out


def _expect_dict(grasp):
    if not isinstance(grasp, dict):
        raise TypeError("grasp: expected a dict (the JSON contract's record), got " + repr(grasp)[:80])


def judge_line(line, as_double=False, outward_normals=False):
    """Judge one JSON Lines record exactly as ``concur judge`` does (with
    ``--as-double``, ``--outward-normals`` as asked) and return its output
    line (an error object for a bad record, never an exception)."""
    return _concur.judge_line(line, bool(as_double), bool(outward_normals))


def judge_file_range(input, start, end, output, as_double=False, outward_normals=False, fast=False, threads=1):
    """Judge bytes ``[start, end)`` of the JSON Lines file ``input`` (whole
    lines: ``start`` at a line's beginning, ``end`` after a newline or at the
    end of the file) into the file ``output``, in one call into C++ without
    the GIL: one partition of a larger file, the way examples/dask_judge.py
    scales out (docs/scale-out.md).

    ``output`` gets one line per input line, each exactly as ``concur judge``
    writes it (``fast=True`` as ``--fast``, ``threads`` as ``--threads``),
    except that ids are not checked for uniqueness: the caller sees the whole
    stream.  Returns ``(lines, failed, id_hashes)``: the line count, the
    number of error lines, and a uint64 array of each line's id hash (64-bit
    FNV-1a of the id's canonical JSON text, 0 for a line without a readable
    id) for finding repeated ids across partitions (equal hashes: compare the
    ids' texts, which start each output line).  Memory: the range's bytes
    and judge_stream's bounded buffers.
    """
    for name, v in (("input", input), ("output", output)):
        if not isinstance(v, (str, os.PathLike)):
            raise TypeError(f"{name}: expected a path, got " + type(v).__name__)
    for name, v in (("start", start), ("end", end), ("threads", threads)):
        if isinstance(v, bool) or not isinstance(v, int):
            raise TypeError(f"{name}: expected an int, got " + type(v).__name__)
    return _concur.judge_file_range(os.fspath(input), start, end, os.fspath(output), bool(as_double),
                                    bool(outward_normals), bool(fast), threads)


def draw(grasp, name=None, outward_normals=False):
    """The picture of one grasp (the contract's dict, as for ``judge``): an SVG
    document as a str, exactly what ``concur draw`` writes.  The title shows
    ``name``, or the grasp's ``id`` when ``name`` is None.  Raises ValueError
    for bad input, like ``judge``."""
    _expect_dict(grasp)
    if name is None:
        name = "" if grasp.get("id") is None else str(grasp.get("id"))
    return _concur.draw_svg(grasp, name, bool(outward_normals))


def judge_batch(positions, normals, mu, outward_normals=False, fast=False, threads=1, critical=False,
                certificate=False):
    """Judge N grasps given as arrays.

    ``positions`` and ``normals`` have shape (N, 3, 3) (grasp, contact,
    coordinate), or (3, 3) for one grasp (a batch of one); ``mu`` has shape
    (), (N,) or (N, 3) (each contact's own coefficient).  Values are converted to float64
    and each is taken as its exact binary value.  Normals point into the
    object, or out of it with ``outward_normals=True`` (negated, exactly).

    Returns a dict of numpy arrays: ``ok`` (N,) (False for a row that could
    not be judged, whose message is in ``error``, a list of N str or None),
    ``sector_exists`` and ``sector_tangent`` (N, 3), ``criterion`` (N,),
    ``failed_step`` (N,) (0 when the verdict is true), ``exists`` (N,),
    ``polygon_kind`` and ``equilibrium_kind`` (N,) codes (see KIND_NAMES),
    ``polygon_bounded`` (N,), ``force_closure`` (N,); ``tie_criterion``,
    ``tie_polygon``, ``tie_force_closure`` (N,) int8, how close each verdict
    came to a tie (TIE_NAMES: 0 none, 1 near, 2 exact; -1 for an error row);
    ``area`` (N,) the concurrent polygon's area (certified as in docs/cli.md;
    inf or 0 beyond binary64's range, where ``judge`` gives a decimal string)
    and ``forces`` (N, 3, 3) the force-closure witness (contact, coordinate;
    largest of length 1), both double approximations, NaN where there is none.  A bad row does not stop
    the others.  ``fast=True`` is ``judge --fast`` (no CGAL Boolean polygon:
    the same verdicts and kinds, several times faster); ``threads=N`` judges
    on N threads (1 to 256; rows are independent, results in row order).
    Ctrl-C arrives within 20 ms of a row's end.  ``critical=True`` adds
    ``critical_mu`` (N,): each grasp's exact critical friction coefficient
    mu* (of the common scale for per-contact mu), as its nearest double,
    inf when never force-closure, NaN for an error row (critical_mu_batch
    has mu_T*, margins and samples too).  ``certificate=True`` adds
    ``certificate``, a list of N dicts (None for an error row): each row's
    exact certificate of its force-closure verdict, as ``judge`` gives it.
    """
    out = _concur.judge_batch(*_batch_arrays(positions, normals, mu, outward_normals), bool(fast), int(threads),
                              bool(critical), bool(certificate))
    if certificate:
        out["certificate"] = [None if t is None else json.loads(t) for t in out["certificate"]]
    return out


def _batch_arrays(positions, normals, mu, outward_normals):
    """The batch calls' arrays: float64, contiguous, normals made inward, a
    scalar mu repeated for every grasp."""
    import numpy as np  # only the batch interface needs numpy

    for name, x in (("positions", positions), ("normals", normals), ("mu", mu)):
        if x is None:
            raise TypeError(f"{name}: expected an array of numbers, got None")
        if np.iscomplexobj(x):
            raise TypeError(f"{name}: expected real numbers, got complex values")
    p = np.ascontiguousarray(positions, dtype=np.float64)
    n = np.ascontiguousarray(normals, dtype=np.float64)
    if p.ndim == 2 and n.ndim == 2:  # one grasp, (3, 3): a batch of one
        p, n = p[np.newaxis], n[np.newaxis]
        if np.ndim(mu) == 1 and np.shape(mu) == (3,):
            mu = np.asarray(mu, dtype=np.float64)[np.newaxis]
    if outward_normals:
        n = -n  # exact in binary64
    m = np.asarray(mu, dtype=np.float64)
    if m.ndim == 0:  # one mu for every grasp (ascontiguousarray would make it 1-d)
        m = np.full(p.shape[0] if p.ndim == 3 else 0, float(m))
    return p, n, np.ascontiguousarray(m)


def critical_mu(grasp, outward_normals=False, digits=17):
    """The exact critical friction coefficients of one grasp (the contract's
    dict, as for ``judge``): the ``critical_mu`` object of ``concur judge
    --critical-mu`` (docs/critical-friction.md, docs/cli.md).

    ``force_closure`` is mu* (the grasp is force-closure exactly for mu >
    mu*; at mu* itself it is not), ``polygon`` is mu_T* (the concurrent
    polygon is 2-dimensional exactly for mu > mu_T*).  Each holds the exact
    value (``mu`` as "p/q" when rational; else ``polynomial`` in u = mu**2
    with its isolating ``u_interval``), ``approx`` (the nearest double),
    ``decimal`` (``digits`` significant digits, certified), ``infinite`` and
    the ``events`` that fix it.  ``margin`` is mu / mu*.  For a grasp with
    per-contact mu, ``parameter`` is "scale": the values are the common factor
    lambda of every contact's mu.
    """
    _expect_dict(grasp)
    return json.loads(_concur.critical_mu_json(grasp, bool(outward_normals), int(digits)))


def profile(grasp, outward_normals=False, digits=17):
    """The friction profile of one grasp: every breakpoint over mu in [0, inf)
    of the criterion verdict, the polygon kind and force closure, exactly, with
    the verdicts on each interval between them (``concur profile``)."""
    _expect_dict(grasp)
    return json.loads(_concur.profile_json(grasp, bool(outward_normals), int(digits)))


def critical_mu_batch(positions, normals, mu, outward_normals=False, samples=None, threads=1):
    """mu* of N grasps given as arrays (shapes as for ``judge_batch``; ``mu``
    has shape (), (N,) or (N, 3) for per-contact coefficients, whose results
    are then the common scale lambda*).  Only the directions of per-contact mu
    matter; a grasp-wide mu is used for the margin only.

    Returns a dict of numpy arrays: ``force_closure`` (N,) mu* as the nearest
    double (inf when never force-closure), ``polygon`` (N,) mu_T*, ``margin``
    (N,) mu / mu* (inf when mu* = 0 < mu), ``rational`` (N,) whether mu* is
    rational, ``ok`` (N,) and ``error`` (list of N str or None); with
    ``samples`` (an array of M friction coefficients), also ``p_samples`` (N,):
    the fraction of samples above mu*, decided exactly.  NaN where a row
    failed.
    """
    import numpy as np

    p, n, m = _batch_arrays(positions, normals, mu, outward_normals)
    s = None if samples is None else np.ascontiguousarray(np.asarray(samples, dtype=np.float64).ravel())
    return _concur.critical_mu_batch(p, n, m, s, int(threads))


def probability_force_closure(mu_star, distribution, *params):
    """P(force closure) = P(mu > mu*) for a random friction coefficient, in
    closed form, for an array of mu* (``critical_mu_batch(...)["force_closure"]``).

    ``distribution`` is ``"normal"`` with ``(mean, sd)``: Phi((mean - mu*) /
    sd); ``"uniform"`` with ``(low, high)``: the clamped (high - mu*) / (high -
    low).  (For samples, pass them to ``critical_mu_batch``: the comparison is
    then exact.)  Returns an array shaped like ``mu_star``; 0 where mu* is
    infinite.  The doubles come from the correctly rounded mu*.
    """
    import math
    import numpy as np

    x = np.asarray(mu_star, dtype=np.float64)
    if distribution == "normal":
        if len(params) != 2:
            raise TypeError("normal: expected (mean, sd)")
        mean, sd = (float(v) for v in params)
        if not sd > 0:
            raise ValueError("sd: must be > 0")
        erfc = np.frompyfunc(math.erfc, 1, 1)
        out = 0.5 * erfc((x - mean) / (sd * math.sqrt(2.0))).astype(np.float64)
    elif distribution == "uniform":
        if len(params) != 2:
            raise TypeError("uniform: expected (low, high)")
        low, high = (float(v) for v in params)
        if not low < high:
            raise ValueError("uniform: low must be < high")
        out = np.clip((high - x) / (high - low), 0.0, 1.0)
    else:
        raise ValueError(f"distribution: expected 'normal' or 'uniform', got {distribution!r}")
    return np.where(np.isinf(x), 0.0, out)
