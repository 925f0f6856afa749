"""Rewrite the README's generated sections (parameters, passes, layers, views) from the code:
``python -m wgpu_ocean.docs`` (tests/test_readme.py checks they are current)."""

from __future__ import annotations

import re
import sys
from pathlib import Path

from . import views
from .params import params_markdown
from .passes import layers_markdown, passes_markdown

SECTIONS = {"params": params_markdown, "passes": passes_markdown, "layers": layers_markdown, "views": views.markdown}


def rewrite(text: str) -> str:
    for name, make in SECTIONS.items():
        text = re.sub(rf"(<!-- {name}:begin -->\n).*?(<!-- {name}:end -->)",
                      lambda m, make=make: m.group(1) + make() + m.group(2), text, flags=re.S)
    return text


def main(readme: str = "README.md") -> int:
    path = Path(readme)
    path.write_text(rewrite(path.read_text()))
    print(f"rewrote the generated sections of {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
