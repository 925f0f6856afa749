"""README's parameter table: ``python -m wgpu_ocean.params``."""

from .keys import params_markdown

print(params_markdown())
