"""Bindings declared once: the WGSL declarations, the bind-group layout and the bind-group entries of
a shader all come from one list.

A pass (or a shared WGSL chunk, such as a surface model's) declares what it binds as data::

    BINDINGS = Bindings(uniform("frame", "Frame"), texture("sky_cube", "cube"), sampler("sky_sampler"))

and its WGSL file holds ``{{BINDINGS}}`` where ``BINDINGS.wgsl()`` writes the ``@group @binding``
lines, numbered here and nowhere else. ``layout(device)`` makes the bind-group layout and
``group(device, layout, resources)`` the bind group, taking each binding's resource by its name from a
mapping (a buffer, sampler or texture view), so a renamed or missing resource is an error naming it
rather than a silently shifted binding. (pygfx's ``Binding`` objects are the model.)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import wgpu

FRAGMENT = wgpu.ShaderStage.FRAGMENT
VERTEX = wgpu.ShaderStage.VERTEX
COMPUTE = wgpu.ShaderStage.COMPUTE

_SCALAR = {"float": "f32", "unfilterable-float": "f32", "uint": "u32", "sint": "i32"}


@dataclass(frozen=True)
class Binding:
    """One resource a shader binds: its WGSL variable name (also the resource's key), the WGSL type
    declared, and the layout entry's resource part (``{"buffer": ...}``, ``{"texture": ...}``, ...)."""

    name: str
    wgsl_var: str  # what follows "var": "<uniform> frame: Frame", " sky_cube: texture_cube<f32>"
    layout: tuple  # the layout entry's (key, value items) without binding and visibility, hashable

    def layout_entry(self, binding: int, visibility: int) -> dict:
        key, items = self.layout
        return {"binding": binding, "visibility": visibility, key: dict(items)}


def uniform(name: str, struct: str, dynamic_offset: bool = False) -> Binding:
    """A uniform block; ``dynamic_offset``: bound at an offset given with each set_bind_group."""
    items = (("type", "uniform"), ("has_dynamic_offset", True)) if dynamic_offset else (("type", "uniform"),)
    return Binding(name, f"<uniform> {name}: {struct}", ("buffer", items))


def storage(name: str, wgsl_type: str, writable: bool = False) -> Binding:
    access, kind = ("read_write", "storage") if writable else ("read", "read-only-storage")
    return Binding(name, f"<storage, {access}> {name}: {wgsl_type}", ("buffer", (("type", kind),)))


def texture(name: str, dimension: str = "2d", sample: str = "float") -> Binding:
    """A sampled texture: ``dimension`` "2d", "2d-array" or "cube"; ``sample`` "float",
    "unfilterable-float" (e.g. rgba32float without float32-filterable), "uint", "sint" or "depth"."""
    suffix = dimension.replace("-", "_")
    if sample == "depth":
        wgsl_type = f"texture_depth_{suffix}"
    else:
        wgsl_type = f"texture_{suffix}<{_SCALAR[sample]}>"
    return Binding(name, f" {name}: {wgsl_type}",
                   ("texture", (("sample_type", sample), ("view_dimension", dimension))))


def storage_texture(name: str, texture_format: str, dimension: str = "2d", access: str = "write-only") -> Binding:
    wgsl_access = {"write-only": "write", "read-only": "read", "read-write": "read_write"}[access]
    suffix = dimension.replace("-", "_")
    return Binding(name, f" {name}: texture_storage_{suffix}<{texture_format}, {wgsl_access}>",
                   ("storage_texture", (("access", access), ("format", texture_format), ("view_dimension", dimension))))


def sampler(name: str, filtering: bool = True) -> Binding:
    return Binding(name, f" {name}: sampler", ("sampler", (("type", "filtering" if filtering else "non-filtering"),)))


class Bindings:
    """An ordered set of bindings for one bind group, numbered by position.

    Arguments may be bindings or other ``Bindings`` (a shared chunk's), flattened in order; a name
    given twice must be the same declaration both times (a chunk and its user may both list it).
    """

    def __init__(self, *items, group: int = 0, visibility: int = FRAGMENT):
        self.index, self.visibility = group, visibility
        self.items: list[Binding] = []
        seen: dict[str, Binding] = {}
        for binding in _flatten(items):
            if binding.name in seen:
                if seen[binding.name] != binding:
                    raise ValueError(f"binding {binding.name!r} declared twice, differently: "
                                     f"{seen[binding.name].wgsl_var!r} and {binding.wgsl_var!r}")
                continue
            seen[binding.name] = binding
            self.items.append(binding)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(b.name for b in self.items)

    def wgsl(self) -> str:
        """The WGSL declarations, one line each, for the shader's ``{{BINDINGS}}`` placeholder."""
        return "\n".join(f"@group({self.index}) @binding({i}) var{b.wgsl_var};" for i, b in enumerate(self.items))

    def numbered(self, only=None) -> list[tuple[int, Binding]]:
        """(number, binding) of each binding, or of those named in ``only`` (one entry point of a
        shader that declares several: its layout holds just what it binds, under the shader's numbers)."""
        if only is not None:
            unknown = sorted(set(only) - set(self.names))
            if unknown:
                raise KeyError(f"no binding named {', '.join(unknown)} (declared: {', '.join(self.names)})")
        return [(i, b) for i, b in enumerate(self.items) if only is None or b.name in only]

    def layout_entries(self, only=None) -> list[dict]:
        return [b.layout_entry(i, self.visibility) for i, b in self.numbered(only)]

    def layout(self, device, only=None) -> wgpu.GPUBindGroupLayout:
        return device.create_bind_group_layout(entries=self.layout_entries(only))

    def entries(self, resources: Mapping[str, Any], only=None) -> list[dict]:
        numbered = self.numbered(only)
        missing = [b.name for _, b in numbered if b.name not in resources]
        if missing:
            raise KeyError(f"no resource for binding(s) {', '.join(missing)} (have: {', '.join(sorted(resources))})")
        return [{"binding": i, "resource": _resource(resources[b.name])} for i, b in numbered]

    def group(self, device, layout, resources: Mapping[str, Any], label: str = "", only=None) -> wgpu.GPUBindGroup:
        return device.create_bind_group(label=label, layout=layout, entries=self.entries(resources, only))


def _flatten(items):
    for item in items:
        if isinstance(item, Bindings):
            yield from item.items
        elif isinstance(item, Binding):
            yield item
        else:
            yield from _flatten(item)


def _resource(value):
    # Buffers are bound whole; samplers and texture views are their own resource.
    return {"buffer": value} if isinstance(value, wgpu.GPUBuffer) else value


class BindGroupCache:
    """Bind groups by the identity of the resources they bind, so a steady frame makes none.

    A frame's targets (or their stand-ins) only change on a resize or when a pass is skipped; the
    few combinations seen are kept (each with its resources, so an id is never reused while it is a
    key), the least recently used dropped past ``size``.
    """

    def __init__(self, bindings: Bindings, layout, size: int = 16):
        self.bindings, self.layout, self.size = bindings, layout, size
        self._groups: dict[tuple, tuple] = {}

    def get(self, device, resources: Mapping[str, Any], label: str = "") -> wgpu.GPUBindGroup:
        bound = tuple(resources[name] for name in self.bindings.names if name in resources)
        key = tuple(id(r) for r in bound)
        if key in self._groups:
            self._groups[key] = self._groups.pop(key)  # most recently used last
        else:
            if len(self._groups) >= self.size:
                self._groups.pop(next(iter(self._groups)))
            self._groups[key] = (self.bindings.group(device, self.layout, resources, label), bound)
        return self._groups[key][0]

    def clear(self) -> None:
        self._groups.clear()
