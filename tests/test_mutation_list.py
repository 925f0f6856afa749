"""The mutation list (tests/mutation/mutations.toml) still lands where it says: a module moved or a
line rewritten would otherwise retire its mutation silently until the next full count, which takes
most of an hour and is rarely run."""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests" / "mutation"))

import mutate  # noqa: E402


def test_every_mutation_applies_where_it_says():
    files = mutate.project_files(ROOT)
    stale = []
    for mutation in mutate.load_mutations():
        hits, total = mutate.locate(mutation, ROOT, files)
        if total != mutation.count:
            stale.append(f"{mutation.id}: {total} matches (want {mutation.count}) in {mutation.files}")
    assert not stale, "mutations that no longer land (update their files or pattern):\n" + "\n".join(stale)
