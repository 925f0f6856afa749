"""Rewrite the documentation's generated sections (parameters, passes, layers, views) from the code:
``python -m wgpu_ocean.docs`` (tests/test_readme.py checks they are current). Each section sits
between ``<!-- NAME:begin -->`` and ``<!-- NAME:end -->`` in the file of docs/ whose text it belongs to."""

from __future__ import annotations

import re
import sys
from pathlib import Path

from . import views
from .params import params_markdown
from .passes import PASSES, layers_markdown, passes_markdown
from .surface import COMPUTE_PASSES

# name -> (the file holding it, relative to the repository root, the function that writes it)
SECTIONS = {
    "params": ("docs/parameters.md", params_markdown),
    "passes": ("docs/architecture.md", lambda: passes_markdown((*COMPUTE_PASSES, *PASSES))),
    "layers": ("docs/architecture.md", layers_markdown),
    "views": ("docs/architecture.md", views.markdown),
}


def rewrite(text: str, names) -> str:
    for name in names:
        make = SECTIONS[name][1]
        text = re.sub(rf"(<!-- {name}:begin -->\n).*?(<!-- {name}:end -->)",
                      lambda m, make=make: m.group(1) + make() + m.group(2), text, flags=re.S)
    return text


def main(root: str = ".") -> int:
    for file in dict.fromkeys(file for file, _ in SECTIONS.values()):
        path = Path(root) / file
        path.write_text(rewrite(path.read_text(), [name for name, (f, _) in SECTIONS.items() if f == file]))
        print(f"rewrote the generated sections of {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
