"""The documentation's tables and lists generated from the code (parameters, passes, layers, views)
are current, and the README stays a five-minute read whose links lead somewhere."""

import re
from pathlib import Path

import pytest

from wgpu_ocean.docs import SECTIONS

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
README_MAX_LINES = 300


def section(name: str) -> str | None:
    found = re.search(rf"<!-- {name}:begin -->\n(.*?)<!-- {name}:end -->", (ROOT / SECTIONS[name][0]).read_text(), re.S)
    return found.group(1) if found else None


@pytest.mark.parametrize("name", SECTIONS)
def test_generated_section_is_current(name):
    text = section(name)
    assert text is not None, f"{SECTIONS[name][0]} lacks the {name}:begin/{name}:end markers"
    assert text.strip() == SECTIONS[name][1]().strip(), (
        f"{SECTIONS[name][0]}'s {name} section is stale: run python -m wgpu_ocean.docs to rewrite the generated sections")


def test_the_readme_is_short_and_its_contents_list_matches_its_sections():
    text = README.read_text()
    assert text.count("\n") < README_MAX_LINES
    headings = re.findall(r"^## (.+)$", text, re.M)
    contents = text.split("## Contents\n", 1)[1].split("\n## ", 1)[0]
    listed = re.findall(r"^- \[(.+?)\]\(#[^)]*\)", contents, re.M)
    assert listed == [h for h in headings if h != "Contents"]


@pytest.mark.parametrize("path", [README, *sorted((ROOT / "docs").glob("*.md"))], ids=lambda p: p.name)
def test_relative_links_lead_to_files_and_headings_that_exist(path):
    text = path.read_text()
    for target in re.findall(r"\]\(([^)#\s]*)(#[^)\s]*)?\)", text):
        file, anchor = target
        if file.startswith(("http://", "https://")):
            continue
        linked = (path.parent / file) if file else path
        assert linked.exists(), f"{path.name} links to {file}, which does not exist"
        if anchor and linked.suffix == ".md":
            slugs = {re.sub(r"[^\w\- ]", "", h).strip().lower().replace(" ", "-")
                     for h in re.findall(r"^#+ (.+)$", linked.read_text(), re.M)}
            assert anchor[1:] in slugs, f"{path.name} links to {file}{anchor}, a heading that does not exist"


def test_the_readmes_python_runs_as_written():
    """The Python API section's example, run as it stands (its comments state the shapes)."""
    code = re.search(r"## Python API\n\n```python\n(.*?)```", README.read_text(), re.S).group(1)
    namespace = {}
    exec(compile(code, "README.md", "exec"), namespace)
    assert namespace["image"].shape == (180, 320, 3) and namespace["frame"].shape == (360, 640, 4)
    assert namespace["heights"].shape == (2,)
