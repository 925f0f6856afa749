"""Mutation score: apply one-line bugs to a scratch copy of the project and see whether the tests fail.

    .venv/bin/python tests/mutation/mutate.py            # every mutation in mutations.toml
    .venv/bin/python tests/mutation/mutate.py --only fresnel_f0,fog_off
    .venv/bin/python tests/mutation/mutate.py --list     # where each mutation lands, nothing run

Each mutation in ``mutations.toml`` names the files it may touch (globs), a regular expression that
finds its place, and what replaces it; or two literal strings to ``swap``. It must match exactly
``count`` times (default 1) in those files: a mutation whose pattern no longer matches (the code
moved or changed) is reported as STALE, and one that matches too often as AMBIGUOUS, never silently
skipped. The suite runs with ``-x`` (stop at the first failure) in a scratch copy of the working
tree, the picture tests first since they kill most mutations soonest. A mutation is killed when the
suite fails (or errors, or times out); the kill rate is killed / (killed + survived).

Mutations of the asset builders run with an empty asset cache (the cache key knows the arguments and
the asset version, not the code): otherwise a cached, unmutated asset would hide the bug.
Exit status: 0 when the kill rate reaches --min-rate and nothing is stale or ambiguous, else 1.
"""

from __future__ import annotations

import argparse
import fnmatch
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[2]
MUTATIONS = Path(__file__).with_name("mutations.toml")
# Run first: they see the picture, so most mutations fail there within seconds.
FIRST = ("tests/test_oracles.py", "tests/test_reference_images.py")
# Not run on a mutated copy: it checks the list itself (every pattern lands), so it would fail on
# every mutant and count each as killed.
OWN_TEST = "tests/test_mutation_list.py"
TIMEOUT_S = 1200


@dataclass(frozen=True)
class Mutation:
    id: str
    description: str
    files: tuple[str, ...]
    pattern: str | None = None
    replacement: str | None = None
    swap: tuple[str, str] | None = None
    count: int = 1

    def matches(self, text: str) -> int:
        if self.swap:
            a, b = self.swap
            return min(text.count(a), text.count(b))
        return len(re.findall(self.pattern, text, flags=re.M))

    def apply(self, text: str) -> str:
        if self.swap:
            a, b = self.swap
            marker = "\0swap\0"
            return text.replace(a, marker).replace(b, a).replace(marker, b)
        return re.sub(self.pattern, self.replacement, text, flags=re.M)


def load_mutations(path: Path = MUTATIONS) -> list[Mutation]:
    with open(path, "rb") as f:
        data = tomllib.load(f)
    out = []
    for item in data["mutation"]:
        files = item["files"]
        out.append(Mutation(item["id"], item["description"], tuple([files] if isinstance(files, str) else files),
                            item.get("pattern"), item.get("replacement"),
                            tuple(item["swap"]) if "swap" in item else None, item.get("count", 1)))
        m = out[-1]
        if (m.swap is None) == (m.pattern is None) or (m.pattern is not None and m.replacement is None):
            raise SystemExit(f"{path}: mutation {m.id}: give either pattern + replacement or swap")
    ids = [m.id for m in out]
    if len(set(ids)) != len(ids):
        raise SystemExit(f"{path}: duplicate mutation ids")
    return out


def project_files(root: Path) -> list[str]:
    """Tracked files and untracked ones git does not ignore: the working tree as a clone would see it."""
    listed = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=root, check=True,
                            capture_output=True).stdout.decode().split("\0")
    return [f for f in listed if f and (root / f).is_file()]


def copy_tree(root: Path, files: list[str], dest: Path) -> None:
    for name in files:
        target = dest / name
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(root / name, target)


def locate(mutation: Mutation, tree: Path, files: list[str]) -> tuple[list[str], int]:
    """The files of ``files`` the mutation's globs name and pattern matches, and the total match count."""
    hits, total = [], 0
    for name in files:
        if any(fnmatch.fnmatch(name, glob) for glob in mutation.files):
            n = mutation.matches((tree / name).read_text(encoding="utf-8"))
            if n:
                hits.append(name)
                total += n
    return hits, total


def run_suite(tree: Path, env: dict, timeout: float) -> tuple[str, str, float]:
    """("passed" | "failed" | "timeout", first failing test or "", seconds) of the suite in ``tree``."""
    # Every test file named, the picture tests first (given a folder too, pytest collects the folder
    # in its own order and the files named before it are not run first).
    first = [f for f in FIRST if (tree / f).exists()]
    rest = sorted(str(p.relative_to(tree)) for p in (tree / "tests").rglob("test_*.py") if str(p.relative_to(tree)) not in (*first, OWN_TEST))
    command = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *first, *rest]
    start = time.perf_counter()
    try:
        result = subprocess.run(command, cwd=tree, env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return "timeout", "", time.perf_counter() - start
    seconds = time.perf_counter() - start
    if result.returncode == 0:
        return "passed", "", seconds
    failed = re.search(r"^(?:FAILED|ERROR) (\S+)", result.stdout, flags=re.M)
    return "failed", failed.group(1) if failed else f"exit {result.returncode}", seconds


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--only", help="comma list of mutation ids")
    parser.add_argument("--list", action="store_true", help="show where each mutation lands; run nothing")
    parser.add_argument("--min-rate", type=float, default=0.9, help="kill rate needed for exit status 0")
    parser.add_argument("--no-baseline", action="store_true", help="skip the unmutated run")
    parser.add_argument("--timeout", type=float, default=TIMEOUT_S, help="seconds per suite run")
    args = parser.parse_args(argv)

    mutations = load_mutations()
    if args.only:
        wanted = set(args.only.split(","))
        unknown = wanted - {m.id for m in mutations}
        if unknown:
            parser.error(f"unknown mutation ids: {', '.join(sorted(unknown))}")
        mutations = [m for m in mutations if m.id in wanted]

    files = project_files(ROOT)
    scratch = Path(tempfile.mkdtemp(prefix="wgpu-ocean-mutate-"))
    try:
        copy_tree(ROOT, files, scratch)
        env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
        env.pop("PYTHONPATH", None)
        if not args.list and not args.no_baseline:
            status, failed, seconds = run_suite(scratch, env, args.timeout)
            print(f"baseline (unmutated): {status} in {seconds:.0f} s {failed}", flush=True)
            if status != "passed":
                print("the unmutated suite must pass first", file=sys.stderr)
                return 1
        results = []
        for m in mutations:
            hits, total = locate(m, scratch, files)
            if total != m.count:
                status = "STALE" if total == 0 else "AMBIGUOUS"
                results.append((m, status, f"{total} matches (want {m.count}) in {m.files}", 0.0))
            elif args.list:
                results.append((m, "applies", ", ".join(hits), 0.0))
            else:
                originals = {name: (scratch / name).read_text(encoding="utf-8") for name in hits}
                private_cache = None
                if any("asset" in name for name in hits):
                    private_cache = tempfile.mkdtemp(prefix="wgpu-ocean-mutate-cache-")
                try:
                    for name, text in originals.items():
                        (scratch / name).write_text(m.apply(text), encoding="utf-8")
                    run_env = dict(env, WGPU_OCEAN_CACHE=private_cache) if private_cache else env
                    status, failed, seconds = run_suite(scratch, run_env, args.timeout)
                finally:
                    for name, text in originals.items():
                        (scratch / name).write_text(text, encoding="utf-8")
                    if private_cache:
                        shutil.rmtree(private_cache, ignore_errors=True)
                verdict = {"passed": "SURVIVED", "failed": "killed", "timeout": "killed (timeout)"}[status]
                results.append((m, verdict, failed, seconds))
            _, verdict, detail, seconds = results[-1]
            print(f"{m.id:<28} {verdict:<16} {seconds:6.0f} s  {detail}", flush=True)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)

    if args.list:
        return 0 if all(v == "applies" for _, v, _, _ in results) else 1
    killed = sum(v.startswith("killed") for _, v, _, _ in results)
    survived = [m for m, v, _, _ in results if v == "SURVIVED"]
    broken = [m for m, v, _, _ in results if v in ("STALE", "AMBIGUOUS")]
    rate = killed / max(killed + len(survived), 1)
    print(f"\nkill rate: {killed}/{killed + len(survived)} = {rate:.0%}"
          f"{f'; {len(broken)} stale or ambiguous' if broken else ''}")
    for m in survived:
        print(f"  survived: {m.id}: {m.description}")
    for m in broken:
        print(f"  does not apply: {m.id}: {m.description}")
    return 0 if rate >= args.min_rate and not broken else 1


if __name__ == "__main__":
    sys.exit(main())
