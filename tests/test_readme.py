"""The README's tables and lists generated from the code (parameters, passes, layers, views): keep them current."""

import re
from pathlib import Path

import pytest

from wgpu_ocean.docs import SECTIONS

README = Path(__file__).resolve().parent.parent / "README.md"


def section(name: str) -> str | None:
    found = re.search(rf"<!-- {name}:begin -->\n(.*?)<!-- {name}:end -->", README.read_text(), re.S)
    return found.group(1) if found else None


@pytest.mark.parametrize("name", SECTIONS)
def test_readme_generated_section_is_current(name):
    text = section(name)
    assert text is not None, f"README lacks the {name}:begin/{name}:end markers"
    assert text.strip() == SECTIONS[name]().strip(), (
        f"README's {name} section is stale: run python -m wgpu_ocean.docs to rewrite the generated sections")
