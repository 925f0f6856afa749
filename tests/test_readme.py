"""The README's parameter table is generated from the parameter model; keep it current."""

import re
from pathlib import Path

from wgpu_ocean.params import params_markdown

README = Path(__file__).resolve().parent.parent / "README.md"


def test_readme_parameter_table_is_current():
    text = README.read_text()
    table = re.search(r"<!-- params:begin -->\n(.*?)\n<!-- params:end -->", text, re.S)
    assert table, "README lacks the params:begin/params:end markers"
    assert table.group(1).strip() == params_markdown().strip(), (
        "README's parameter table is stale: paste the output of python -m wgpu_ocean.params between the markers"
    )
