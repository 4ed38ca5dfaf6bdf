"""``python -m tests.mutation [--sample N] [--seed S] [--jobs J] [--planted] [GROUP...]``

Mutants of ``GROUP``s (perception, chart, runner, yamlsource, navigation, cli, people, behaviors, ros;
all by default) run against their modules' tests in private copies of the checkout; prints
``mutation_score_<group>:`` and ``mutation_score_total:`` lines, then every surviving mutant.
``--planted`` instead plants the named bugs of tests/mutation/planted.py and says which tests
caught each (exit 1 if one slipped).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from collections import defaultdict
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from queue import Queue

from tests.mutation.mutants import Mutant, mutants_of, named, sample
from tests.mutation.planted import PLANTS, Plant, planted_source
from tests.mutation.reach import RCFILE, Reach
from tests.mutation.targets import GROUPS, group_of, sources, tests_for
from tests.mutation.workspace import FAILED, INTERRUPTED, PASSED, USAGE, Workspace

ROOT = Path(__file__).resolve().parents[2]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tests.mutation", description=__doc__.split("\n\n")[1])
    parser.add_argument("groups", nargs="*", metavar="GROUP", help=f"of {', '.join(GROUPS)}")
    parser.add_argument("--sample", type=int, help="mutants drawn at random (default: all)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the sample")
    parser.add_argument("--jobs", type=int, default=2, help="workers, each with its own copy")
    parser.add_argument("--planted", action="store_true", help="plant the named bugs instead")
    parser.add_argument("--mutants", type=Path, metavar="FILE",
                        help="judge only the mutants named in FILE, as a run prints them")  # fmt: skip
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="ateks-mutation-") as scratch:
        pool = Queue()
        for _ in range(max(1, args.jobs)):
            pool.put(Workspace(ROOT, Path(scratch)))
        if args.planted:
            return _planted(pool, args.jobs)
        return _mutation(pool, args, Path(scratch))


def _planted(pool: Queue, jobs: int) -> int:
    def plant(bug: Plant) -> tuple[Plant, tuple[str, ...]]:
        workspace = pool.get()
        try:
            text = planted_source(bug, (ROOT / bug.path).read_text())
            with workspace.patched(bug.path, text):
                run = workspace.pytest(list(bug.tests), first_failure=False, timeout=1800)
            return bug, run.failed
        finally:
            pool.put(workspace)

    slipped = 0
    with ThreadPoolExecutor(jobs) as threads:
        for bug, failed in threads.map(plant, PLANTS):
            verdict = "caught" if len(failed) >= bug.at_least else "SLIPPED THROUGH"
            slipped += len(failed) < bug.at_least
            print(f"planted: {bug.name}: {verdict} by {len(failed)} test(s) (needs {bug.at_least})")
            for test in failed:
                print(f"    {test}")
    print(f"planted_caught: {len(PLANTS) - slipped}/{len(PLANTS)}")
    return 1 if slipped else 0


def _mutation(pool: Queue, args, scratch: Path) -> int:
    every = mutants_of(ROOT, sources(ROOT, args.groups or None))
    chosen = named(every, args.mutants.read_text()) if args.mutants else sample(every, args.sample, args.seed)
    print(f"mutants: {len(chosen)}", flush=True)
    reach = _baseline(pool, sorted({t for m in chosen for t in tests_for(m.path)}), scratch, args.jobs)

    def judge(mutant: Mutant) -> tuple[Mutant, str]:
        tests = reach.tests_for(mutant.path, mutant.line, set(tests_for(mutant.path)))
        if not tests:
            return mutant, "survived (no test runs this line)"
        workspace = pool.get()
        try:
            with workspace.patched(mutant.path, mutant.source(ROOT)):
                run = workspace.pytest(tests, first_failure=True, timeout=3 * reach.cost(tests) + 60)
            if run.code is None:
                return mutant, "killed (timeout)"
            if run.code in (FAILED, INTERRUPTED) or (run.code == USAGE and _not_collected(run.stdout)):
                return mutant, "killed"
            return mutant, "survived" if run.code == PASSED else f"error (pytest exit {run.code})"
        finally:
            pool.put(workspace)

    verdicts: dict[str, list[tuple[Mutant, str]]] = defaultdict(list)
    with ThreadPoolExecutor(args.jobs) as threads:
        for done, (mutant, verdict) in enumerate(threads.map(judge, chosen), 1):
            verdicts[group_of(mutant.path)].append((mutant, verdict))
            print(f"[{done}/{len(chosen)}] {verdict}: {mutant.name()}", file=sys.stderr, flush=True)
    scored = 0
    killed_total = 0
    for group in GROUPS:
        judged = [v for _, v in verdicts.get(group, []) if not v.startswith("error")]
        if judged:
            killed = sum(v.startswith("killed") for v in judged)
            print(f"mutation_score_{group}: {killed / len(judged):.3f} ({killed}/{len(judged)})")
            scored += len(judged)
            killed_total += killed
    print(f"mutation_score_total: {killed_total / max(scored, 1):.3f} ({killed_total}/{scored})")
    for group in GROUPS:
        for mutant, verdict in sorted(verdicts.get(group, [])):
            if not verdict.startswith("killed"):
                print(f"{verdict}: {mutant.name()}")
    return 0


def _not_collected(output: str) -> bool:
    """pytest's usage error when a named test's module (or the conftest) no longer imports: the
    mutant broke the import, which the unmutated baseline did not."""
    return "found no collectors for" in output or "while loading conftest" in output


def _baseline(pool: Queue, tests: list[str], scratch: Path, jobs: int) -> Reach:
    """The unmutated tests pass (else every mutant would look killed), under coverage with one
    context per test: which tests run each line, and how long each test takes."""
    files = sorted({str(f.relative_to(ROOT)) for t in tests
                    for f in ([ROOT / t] if (ROOT / t).is_file() else (ROOT / t).rglob("test_*.py"))})  # fmt: skip
    shares = [files[k::jobs] for k in range(jobs) if files[k::jobs]]
    rcfile = scratch / "coveragerc"
    rcfile.write_text(RCFILE)
    options = ("--cov", "--cov-context=test", f"--cov-config={rcfile}", "--cov-report=",
               "--durations=0", "--durations-min=0")  # fmt: skip

    def run(share: tuple[int, list[str]]):
        k, files = share
        workspace = pool.get()
        try:
            data = scratch / f"coverage-{k}"
            began = time.perf_counter()
            done = workspace.pytest(files, first_failure=False, timeout=7200, options=options,
                                    env={"COVERAGE_FILE": str(data)})  # fmt: skip
            if done.code != PASSED:
                raise SystemExit(f"the unmutated tests fail: {list(done.failed) or done.stdout[-2000:]}")
            print(f"baseline: {len(files)} test files in {time.perf_counter() - began:.0f} s", flush=True)
            return data, done.stdout
        finally:
            pool.put(workspace)

    reach = Reach(ROOT)
    with ThreadPoolExecutor(len(shares)) as threads:
        for data, stdout in threads.map(run, enumerate(shares)):
            reach.add(data, stdout)
    return reach


if __name__ == "__main__":
    sys.exit(main())
