"""Quick mutation check of utm/control: hand-written mutants, each run against the fast tests.

Usage (from the repository root, in the project's virtual environment)::

    python tools/mutation_check.py              # every mutant, the fast test subset
    python tools/mutation_check.py --list       # the mutants and why each one matters
    python tools/mutation_check.py --only remedy-minimum-at-assign arrival-on-xi
    python tools/mutation_check.py --tests tests/test_control_remedy.py

Each mutant is a (file, exact old text, new text, why) entry. The working tree's ``utm/``,
``agents/``, ``tests/``, ``airspaces/``, ``scenarios/`` and ``pyproject.toml`` (with ``--head``
the committed ones) are copied to a temporary directory; the repository itself is never
touched. For each mutant the old text is replaced (it must occur exactly once: a missing text
is reported ``stale``, a repeated one ``ambiguous``; neither is silently skipped), the tests
run with ``pytest -x`` against the copy (``PYTHONPATH`` points there), and the file is
restored. A mutant is ``killed`` when a test fails or errors (or the run times out),
``survived`` when every test passes. Mutants marked equivalent (no observable change, with the
reason) are listed but not run.

With ``--run-equivalent`` the equivalent mutants run too; one that is killed is reported
``not-equivalent`` (its entry is wrong).

Exit status: 0 every mutant killed; 1 a mutant survived; 2 a stale, ambiguous or
not-equivalent entry, or the unmutated tests fail (nothing to measure
against). See docs/mutation-check.md.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COPIED = ("utm", "agents", "tests", "airspaces", "scenarios", "pyproject.toml")

# The fast control and simulator tests, most targeted first (pytest -x stops at the first
# failure, so a killed mutant usually costs a second or two). About 30 s unmutated.
FAST_TESTS = (
    "tests/test_control_mutants.py",
    "tests/test_control_fused.py",
    "tests/test_control_functions.py",
    "tests/test_control_params.py",
    "tests/test_vehicle.py",
    "tests/test_control_law.py",
    "tests/test_control_remedy.py",
    "tests/test_sim.py",
    "tests/test_sim_safety.py",
)


@dataclass(frozen=True)
class Mutant:
    """One hand-written mutation: replace ``old`` (exactly once) by ``new`` in ``file``."""

    name: str
    file: str
    old: str
    new: str
    why: str
    equivalent: str | None = None
    """Why the mutant cannot change behaviour; such mutants are listed but not run."""


MUTANTS: tuple[Mutant, ...] = (
    # --- the discrete-time remedy (utm/control/remedy.py) ---
    Mutant(
        "remedy-minimum-at-assign",
        "utm/control/tube.py",
        "tightest = np.minimum.reduceat(values[order], first)",
        "tightest = values[order][np.append(first[1:], srt.size) - 1]",
        "last binding neighbour wins instead of the tightest (issue 7: 15 conflicts on paper_40)",
    ),
    Mutant(
        "remedy-minimum-at-maximum",
        "utm/control/tube.py",
        "np.minimum.reduceat(values[order], first)",
        "np.maximum.reduceat(values[order], first)",
        "min/max swap: a binding pair never lowers the factor below 1",
    ),
    Mutant(
        "remedy-edge-deleted",
        "utm/control/remedy.py",
        "    factor[bind_t] = np.minimum(factor[bind_t], limit_t[bind_t] / out[bind_t])\n",
        "",
        "tube-edge constraint deleted (issue 7: a two-UAV squeeze exceeds the edge bound)",
    ),
    Mutant(
        "remedy-full-pair-share",
        "utm/control/remedy.py",
        "limit = 0.5 * gamma * gap",
        "limit = gamma * gap",
        "dropped the 1/2: each UAV of a pair may use the whole share, the pair can meet",
    ),
    Mutant(
        "remedy-pair-sign",
        "utm/control/remedy.py",
        "step = period * -dot(v_c[pairs.owner], pairs.directed(pairs.u, -1.0))",
        "step = period * dot(v_c[pairs.owner], pairs.directed(pairs.u, -1.0))",
        "sign flip: motion away from a neighbour is limited, motion towards it is not",
    ),
    Mutant(
        "remedy-conflicted-pairs-bound",
        "utm/control/remedy.py",
        "safe = (gap > 0) & (d > 0)",
        "safe = d > 0",
        "a pair already in conflict is constrained too (negative limit: the escape is blocked)",
    ),
    Mutant(
        "remedy-edge-margin-guard",
        "utm/control/remedy.py",
        "bind_t = (margin > 0) & (e > 0) & (out > limit_t)",
        "bind_t = (e > 0) & (out > limit_t)",
        "a UAV already beyond the edge bound is constrained (negative factor)",
    ),
    Mutant(
        "remedy-edge-full-margin",
        "utm/control/remedy.py",
        "limit_t = gamma * margin",
        "limit_t = margin",
        "dropped gamma: one step may reach the edge bound itself",
    ),
    Mutant(
        "remedy-edge-margin-rs-sign",
        "utm/control/remedy.py",
        "margin = half_width - params.r_s - e",
        "margin = half_width + params.r_s - e",
        "sign flip: the edge bound becomes r + r_s, beyond the tube",
    ),
    Mutant(
        "max-period-factor-2",
        "utm/control/remedy.py",
        "return (params.r_a - params.r_s) / (2.0 * v_max)",
        "return (params.r_a - params.r_s) / v_max",
        "dropped term: two UAVs closing at 2 v_max could conflict before becoming neighbours",
    ),
    Mutant(
        "check-period-edge-rs",
        "utm/control/remedy.py",
        "period * v_max >= half_width - params.r_s",
        "period * v_max >= half_width",
        "dropped term: a period that crosses the safe half-width r_t - r_s in one step passes",
    ),
    # --- arrival (Assumption 4) and its caller ---
    Mutant(
        "arrival-on-xi",
        "utm/sim/engine.py",
        "done = arrived(p, p1, p2, r_t, params.eps_0)",
        "done = arrived(p + v / state.l[rows, None], p1, p2, r_t, params.eps_0)",
        "arrival tested on xi instead of p (issue 7): legs switch before p reaches the line",
    ),
    Mutant(
        "arrival-eps0-sign",
        "utm/control/law.py",
        "(q[:, 0] - length >= -eps_0)",
        "(q[:, 0] - length >= eps_0)",
        "sign flip: a UAV must overshoot the finishing line by eps_0",
    ),
    Mutant(
        "arrival-band-dropped",
        "utm/control/law.py",
        "(np.abs(q[:, 1]) <= r) & (q[:, 0] - length >= -eps_0)",
        "(q[:, 0] - length >= -eps_0)",
        "dropped term: a UAV beside the band past the line counts as arrived",
    ),
    # --- the tube law (utm/control/kernel.py, the compiled law) ---
    Mutant(
        "avoid-add-at-assign",
        "utm/control/kernel.py",
        "        avoid[i, 0] += px\n        avoid[i, 1] += py\n",
        "        avoid[i, 0] = px\n        avoid[i, 1] = py\n",
        "last neighbour's push wins instead of the sum over neighbours",
    ),
    Mutant(
        "avoid-sign",
        "utm/control/kernel.py",
        "sat2(linex - ax + ntx * mag, liney - ay + nty * mag, v_max)",
        "sat2(linex + ax + ntx * mag, liney + ay + nty * mag, v_max)",
        "sign flip: UAVs are attracted to each other",
    ),
    Mutant(
        "keep-sign",
        "utm/control/kernel.py",
        "sat2(linex - ax + ntx * mag, liney - ay + nty * mag, v_max)",
        "sat2(linex - ax - ntx * mag, liney - ay - nty * mag, v_max)",
        "sign flip: the tube barrier pushes UAVs out of the tube",
    ),
    Mutant(
        "keep-min-max",
        "utm/control/kernel.py",
        "        if mag > HUGE:\n            mag = HUGE",
        "        if mag < HUGE:\n            mag = HUGE",
        "min/max swap: the tube barrier is always huge",
    ),
    Mutant(
        "line-projection-dropped",
        "utm/control/kernel.py",
        "linex, liney = sx - s23 * u23x, sy - s23 * u23y",
        "linex, liney = sx, sy",
        "dropped A_23 around sat(k1 xi_l)",
        equivalent="xi_l = A_23 (xi - q2) is already in the range of the projector A_23 and "
        "sat only scales it, so A_23 sat(k1 xi_l) = sat(k1 xi_l) (up to rounding)",
    ),
    # --- barriers, saturations, areas, vehicle ---
    Mutant(
        "vm-band-r_a",
        "utm/control/kernel.py",
        "sig = sigma(d, c[TWO_RS], c[R_AS])",
        "sig = sigma(d, c[TWO_RS], c[R_A])",
        "avoidance band ends at r_a instead of r_a + r_s (paper's sigma_m)",
    ),
    Mutant(
        "vm-eps-m-dropped",
        "utm/control/kernel.py",
        "den = c[EPS_M] * d + gap",
        "den = gap",
        "dropped term: the V_m denominator loses (eps_m d)",
    ),
    Mutant(
        "vt-band-swapped",
        "utm/control/kernel.py",
        "sig = sigma(r_t - e, c[R_S], c[R_A])",
        "sig = sigma(r_t - e, c[R_A], c[R_S])",
        "swapped bounds of the tube barrier's bump",
    ),
    Mutant(
        "sat-strict",
        "utm/control/kernel.py",
        "    if norm > a:\n",
        "    if norm >= a:\n",
        "off-by-one comparison in sat",
        equivalent="at norm == a the factor a / norm is exactly 1.0 (a > 0 wherever sat is "
        "called: v_max is validated > 0)",
    ),
    Mutant(
        "sigma-cubic-sign",
        "utm/control/kernel.py",
        "return 1.0 - t * t * (3.0 - 2.0 * t)",
        "return 1.0 - t * t * (3.0 + 2.0 * t)",
        "sign flip in the bump's cubic",
    ),
    Mutant(
        "classify-standby-swapped",
        "utm/control/kernel.py",
        "        return LEFT_STANDBY\n    if y < -r_t and x > 0:\n        return RIGHT_STANDBY",
        "        return RIGHT_STANDBY\n    if y < -r_t and x > 0:\n        return LEFT_STANDBY",
        "left and right standby areas swapped",
    ),
    Mutant(
        "classify-tube-start-inclusive",
        "utm/control/kernel.py",
        "if x > 0 and x <= length:",
        "if x >= 0 and x <= length:",
        "off-by-one: x = 0 in the band is tube, not extension (the area label is reported)",
    ),
    Mutant(
        "helper-ready-sign",
        "utm/control/areas.py",
        "(0, 0, -rt), (0, side, -side * rb),",
        "(0, 0, -rt), (0, side, side * rb),",
        "sign flip: the LR2T helper tube ends r_b outside the band instead of inside",
    ),
    Mutant(
        "left-normal-flipped",
        "utm/control/kernel.py",
        "nx, ny = -uy, ux  # left normal",
        "nx, ny = uy, -ux  # left normal",
        "right normal instead of left: left and right areas and helper tubes mirrored",
    ),
    Mutant(
        "vehicle-lag-sign",
        "utm/control/vehicle.py",
        "v_c + lag * decay",
        "v_c - lag * decay",
        "sign flip in the exact velocity update",
    ),
    Mutant(
        "mutual-reverse-same-sign",
        "utm/control/tube.py",
        "back = -values[:h] if sign < 0 else values[:h]",
        "back = values[:h]",
        "a mutual pair's reverse gets the owner's push, not its opposite: both UAVs pushed alike",
    ),
    Mutant(
        "mutual-reverse-dropped",
        "utm/control/tube.py",
        "return np.concatenate([values[:h], back, values[h:]])",
        "return np.concatenate([values[:h], 0.0 * back, values[h:]])",
        "a mutual pair given once acts on one UAV only (the other neither avoids nor is limited)",
    ),
    Mutant(
        "mutual-reverse-push-same-sign",
        "utm/control/kernel.py",
        "avoid[b[m], 0] += -push[m, 0]\n        avoid[b[m], 1] += -push[m, 1]",
        "avoid[b[m], 0] += push[m, 0]\n        avoid[b[m], 1] += push[m, 1]",
        "the b-owned direction of a mutual pair gets the a-owned push: both UAVs pushed alike",
    ),
    Mutant(
        "mutual-reverse-push-dropped",
        "utm/control/kernel.py",
        "    for m in range(a.size):\n        avoid[b[m], 0]",
        "    for m in range(0):\n        avoid[b[m], 0]",
        "a mutual pair given once pushes one UAV only (the other does not avoid)",
    ),
    Mutant(
        "neighbours-one-direction",
        "utm/control/law.py",
        "return np.concatenate([a, b]), np.concatenate([b, a])",
        "return a, b",
        "each pair listed once: one UAV of a pair does not see the other",
    ),
)


@dataclass
class Outcome:
    mutant: Mutant
    status: str  # killed, survived, stale, ambiguous, equivalent, not-equivalent
    by: str = ""
    seconds: float = 0.0


_FAILED = re.compile(r"^(?:FAILED|ERROR) (\S+)", re.MULTILINE)


def _copy_tree(dest: Path, head: bool) -> None:
    if head:  # the committed tree, whatever is being edited in the working tree
        archive = subprocess.run(
            ["git", "archive", "HEAD", *COPIED], cwd=ROOT, capture_output=True, check=True
        )
        subprocess.run(["tar", "-x", "-C", str(dest)], input=archive.stdout, check=True)
        return
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", ".hypothesis", ".pytest_cache")
    for name in COPIED:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=ignore)
        elif src.exists():
            shutil.copy2(src, dest / name)


def _pytest(copy: Path, tests: list[str], timeout: float) -> tuple[int | None, str, float]:
    """Run the tests in ``copy``; return (exit code or None on timeout, output, seconds)."""
    shutil.rmtree(copy / ".hypothesis", ignore_errors=True)
    env = dict(os.environ, PYTHONPATH=str(copy), PYTHONDONTWRITEBYTECODE="1")
    cmd = [
        sys.executable, "-m", "pytest", "-x", "-q", "-rfE", "--no-header",
        "-p", "no:cacheprovider", "--hypothesis-seed=0", "-W", "ignore", *tests,
    ]  # fmt: skip
    t0 = time.perf_counter()
    try:
        run = subprocess.run(
            cmd, cwd=copy, env=env, capture_output=True, text=True, timeout=timeout, check=False
        )
    except subprocess.TimeoutExpired:
        return None, "", time.perf_counter() - t0
    return run.returncode, run.stdout + run.stderr, time.perf_counter() - t0


def run_mutant(
    copy: Path, m: Mutant, tests: list[str], timeout: float, run_equivalent: bool = False
) -> Outcome:
    if m.equivalent is not None and not run_equivalent:
        return Outcome(m, "equivalent", m.equivalent)
    target = copy / m.file
    original = target.read_text()
    count = original.count(m.old)
    if count != 1:
        return Outcome(m, "stale" if count == 0 else "ambiguous", f"old text found {count}x")
    target.write_text(original.replace(m.old, m.new))
    try:
        code, out, secs = _pytest(copy, tests, timeout)
    finally:
        target.write_text(original)
    if code is None:
        return Outcome(m, "killed", f"timeout after {timeout:g} s", secs)
    if code == 0:
        if m.equivalent is not None:
            return Outcome(m, "equivalent", "survived, as its reason says", secs)
        return Outcome(m, "survived", "", secs)
    found = _FAILED.findall(out)
    by = found[0] if found else f"pytest exit {code}"
    by = by.removeprefix("tests/test_").replace(".py::", "::")
    if m.equivalent is not None:  # the claim of equivalence is wrong: fix the entry
        return Outcome(m, "not-equivalent", by, secs)
    return Outcome(m, "killed", by, secs)


def _table(outcomes: list[Outcome]) -> str:
    rows = [("mutant", "file", "result", "killed by / note", "time")]
    for o in outcomes:
        secs = f"{o.seconds:.1f} s" if o.seconds else ""
        note = o.by if len(o.by) <= 80 else o.by[:77] + "..."  # full reasons: --list
        rows.append((o.mutant.name, o.mutant.file.removeprefix("utm/"), o.status, note, secs))
    widths = [max(len(r[k]) for r in rows) for k in range(4)]
    lines = []
    for i, r in enumerate(rows):
        lines.append("  ".join(r[k].ljust(widths[k]) for k in range(4)) + "  " + r[4])
        if i == 0:
            lines.append("  ".join("-" * w for w in widths) + "  " + "-" * 6)
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("--only", nargs="+", metavar="NAME", help="run only these mutants")
    ap.add_argument("--tests", nargs="+", metavar="PATH", help="test files (default: fast set)")
    ap.add_argument(
        "--head", action="store_true", help="mutate the committed HEAD, not the working tree"
    )
    ap.add_argument(
        "--run-equivalent",
        action="store_true",
        help="run the mutants marked equivalent too (each should survive)",
    )
    ap.add_argument("--timeout", type=float, default=180.0, help="per-mutant limit, s")
    args = ap.parse_args(argv)

    mutants = list(MUTANTS)
    if args.only:
        unknown = sorted(set(args.only) - {m.name for m in mutants})
        if unknown:
            ap.error(f"unknown mutant(s): {', '.join(unknown)}")
        mutants = [m for m in mutants if m.name in args.only]
    if args.list:
        for m in mutants:
            print(f"{m.name}  ({m.file})\n    {m.why}")
            if m.equivalent:
                print(f"    equivalent: {m.equivalent}")
        return 0
    tests = list(args.tests or FAST_TESTS)

    with tempfile.TemporaryDirectory(prefix="utm-mutants-") as tmp:
        copy = Path(tmp)
        _copy_tree(copy, args.head)
        code, out, secs = _pytest(copy, tests, args.timeout)
        if code != 0:
            print(out[-4000:])
            print(f"the unmutated tests fail (exit {code}): fix them first", file=sys.stderr)
            return 2
        print(f"unmutated: {len(tests)} test files pass in {secs:.1f} s; {len(mutants)} mutants")
        outcomes = []
        for m in mutants:
            o = run_mutant(copy, m, tests, args.timeout, args.run_equivalent)
            print(f"  {m.name}: {o.status} {o.by}".rstrip(), flush=True)
            outcomes.append(o)

    print()
    print(_table(outcomes))
    tally: dict[str, int] = {}
    for o in outcomes:
        tally[o.status] = tally.get(o.status, 0) + 1
    print("\n" + ", ".join(f"{n} {s}" for s, n in sorted(tally.items())))
    if tally.get("stale") or tally.get("ambiguous") or tally.get("not-equivalent"):
        print("stale, ambiguous or wrongly equivalent entries: update MUTANTS", file=sys.stderr)
        return 2
    return 1 if tally.get("survived") else 0


if __name__ == "__main__":
    sys.exit(main())
