"""Spectrum FFT: the spectrum sea's fields for this frame's time, in textures the water samples.

Reads: the spectrum parameters (``scene.spectrum``), the time, the foam's coverage and lifetime.
Writes: ``displacement``, ``derivatives`` and ``foam``, float 2-D arrays (one layer per cascade,
N x N, full mip chain): displacement texel (dx, h, dz, dDx/dz), derivatives texel (dh/dx, dh/dz,
dDx/dx, dDz/dz), the choppiness lambda already applied, foam texel (whitecap coverage, 0, 0, 0)
on the breaking cascade's layer (the chunk samples no other, the others hold 0);
texel (i, j) of layer c is the field at x = i L_c / N, z = j L_c / N, repeating with period L_c.
wgsl/spectrum_surface.wgsl samples them.
Runs: when the time, the spectrum, the cascades drawn or the foam changed since the last call:
compute passes of the transforms (per cascade, each in two dispatches, STEPS: evolve + FFT along z
over its wavenumber columns that hold waves, then FFT along x, whose second step writes levels 0
and 1 of the textures (an invocation two rows by two outputs: each 2x2 block of level 0 summed as
the mip pass would) and, with foam, the frame's foam on the breaking cascade's layer; before that,
with foam, the same transforms at the foam history's new lattice times, each folded into the
history (spectrum/foam.py) by the FFT along x itself), then the further mips (one dispatch per
level from FIRST_MIP, reading the level above as a texture, writing its own as a storage texture).
A step stores to buffers, copied after its pass into the textures the next step loads (POINTS,
TEXEL_LEVELS). The WGSL is generated for the size, its bindings declared once (spectrum_fft_wgsl.py).
Only the leading cascades the frame draws are updated. The initial spectrum h0 is made (on the
CPU, float64, by spectrum.SpectrumModel) and uploaded only when a parameter other than the
choppiness changes; a new size or cascade count also remakes the buffers. The textures are
TARGETS: in a renderer the registry (targets.py) makes them and record() is given them; alone
(tests, the bench) the FFT makes its own from the same specs.
Why a pass of its own: it is compute work whose result outlives the frame (a still frame reuses
it), and both water passes sample it.

The textures are rgba32float where the device can filter it (``float32-filterable``), else
rgba16float: a half float is off by up to one unit in its last place (lavapipe truncates when it
stores one), about 1e-3 of the height itself, which is the whole error budget against the float64
twin; float32 keeps the GPU within 1e-6 of it. The mip chain (2x2 means) is the anti-aliasing:
the sampling chunk picks each cascade's level from a pixel's footprint. Loads come from textures,
stores go to buffers (on lavapipe a texel load costs a tenth of a storage-buffer load, a buffer store
half a storage-texture store: spectrum_fft_wgsl.POINTS).
"""

from __future__ import annotations

import copy
import dataclasses
import math

import numpy as np
import wgpu

from ..shaders import load_wgsl, struct_dtype
from ..targets import TargetSpec
from ..timing import record_compute_passes
from ..spectrum import SpectrumModel
from ..spectrum.foam import MAX_STEPS, Foam
from .spectrum_fft_wgsl import (FIRST_RADIX, FOAM_STEPS, MIP_ENTRIES, POINTS, STEPS, TEXEL_LEVELS, WORKGROUP, fft_bindings,
                                fft_source, live_blocks, mip_bindings, mip_entry_bindings, mode_table, per_line, stores_to,
                                stores_texels_to_buffers)
from .sum import surface_part

MIP_WORKGROUP = 8  # spectrum_mips.wgsl's workgroup side (its @workgroup_size, written from this)
FIRST_MIP = 2  # the first mip level spectrum_mips.wgsl makes: the row transform writes levels 0 and 1
UNIFORM_OFFSET_ALIGNMENT = 256
TEXEL_BYTES = {wgpu.TextureFormat.rgba32float: 16, wgpu.TextureFormat.rgba16float: 8}
NO_CASCADE = 0xFFFFFFFF  # spectrum_foam.wgsl's SpectrumFoam.cascade when no crest breaks


def texture_format(device) -> str:
    """rgba32float where the device filters it, else rgba16float (see the module docstring)."""
    if "float32-filterable" in device.features:
        return wgpu.TextureFormat.rgba32float
    return wgpu.TextureFormat.rgba16float


def spectrum_extent(frame) -> tuple[int, int, int]:
    """(N, N, cascades) of the frame's spectrum textures; a texel where the sea is another surface."""
    if surface_part(frame, "spectrum") is None:
        return 1, 1, 1
    params = frame.scene.spectrum
    return params.resolution, params.resolution, params.cascades


# The spectrum textures as frame targets, by the names the sampling chunk binds them under
# (spectrum.py's BINDINGS): the renderer's registry (targets.py) builds them, and counts, keys and
# stands in for them, as for any pass's target; a SpectrumFFT without a renderer (tests, the bench)
# makes its own from the same specs. Full mip chains; format by the device (texture_format).
TEXTURES = {"displacement": "spectrum_displacement_texture", "derivatives": "spectrum_derivatives_texture",
            "foam": "spectrum_foam_texture"}
TARGETS = tuple(TargetSpec(name, texture_format, spectrum_extent, view_dimension="2d-array",
                           usage=(wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.STORAGE_BINDING
                                  | wgpu.TextureUsage.COPY_SRC | wgpu.TextureUsage.COPY_DST),
                           mip_levels=lambda extent: extent[0].bit_length()) for name in TEXTURES.values())


def _h0_key(params):
    """What the initial spectrum depends on: everything but the choppiness (a per-frame uniform)."""
    return dataclasses.replace(params, choppiness=0.0)


class SpectrumFFT:
    """The GPU side of the spectrum sea: h0 upload on change, the per-frame evolve + FFT + foam + mips."""

    name = "spectrum_fft"

    def __init__(self, device, fmt: str | None = None, own_textures: bool = True):
        """``fmt`` forces the texture format (rgba32float or rgba16float); None picks by the device.
        ``own_textures``: make the spectrum textures (TARGETS) itself; False: record() is given them
        (the renderer's registry's)."""
        self.device = device
        self.format = fmt or texture_format(device)
        self.own_textures = own_textures
        self._textures = None  # the textures the bind groups are made for, by TEXTURES key
        self.sampler = device.create_sampler(
            label="spectrum", mag_filter="linear", min_filter="linear", mipmap_filter="linear",
            address_mode_u="repeat", address_mode_v="repeat")
        # Slot 0: the frame's time; slots 1 on: the foam history's lattice times (foam.py), each
        # bound by a dynamic offset, since every dispatch of one submit sees the buffer's last write.
        self._evolve_dtype = struct_dtype("SpectrumEvolve", "spectrum_fft.wgsl")
        self.evolve_uniforms = device.create_buffer(
            label="spectrum evolve", size=(MAX_STEPS + 1) * UNIFORM_OFFSET_ALIGNMENT,
            usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
        self.foam_uniforms = device.create_buffer(
            label="spectrum foam", size=struct_dtype("SpectrumFoam", "spectrum_foam.wgsl").itemsize,
            usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
        self.mip_bindings = mip_bindings(self.format)
        mips = device.create_shader_module(label="spectrum mips", code=load_wgsl(
            "spectrum_mips.wgsl", {"BINDINGS": self.mip_bindings.wgsl(), "MIP_WORKGROUP": str(MIP_WORKGROUP)}))
        self._mip_layouts = {entry: self.mip_bindings.layout(device, mip_entry_bindings(entry)) for entry in MIP_ENTRIES}
        self.mip_pipeline, self.foam_mip_pipeline = (
            device.create_compute_pipeline(
                label=f"spectrum {entry}", compute={"module": mips, "entry_point": entry},
                layout=device.create_pipeline_layout(bind_group_layouts=[self._mip_layouts[entry]]))
            for entry in MIP_ENTRIES)
        self.bindings = fft_bindings(self.format)
        self._step_layouts = {step: self.bindings.layout(device, names) for step, (_, names) in STEPS.items()}
        self._modules: dict[int, object] = {}  # the FFT shader module per N
        # per (N, live blocks): {step: {foam step: pipeline}}
        self._pipelines: dict[tuple[int, int], tuple] = {}
        self._shape = None  # (N, cascades) of the current textures
        self._h0_params = None
        self._recorded_state = None  # what the textures hold: (tick, choppiness, cascades, foam)
        self._history = None  # (what the foam history depends on, its lattice index)
        self._foam_layer = None  # the foam texture's layer that holds the foam (the others hold 0)
        self.model: SpectrumModel | None = None

    # -- what the water binds ------------------------------------------------------------------

    @property
    def resolution(self) -> int:
        return self._shape[0]

    @property
    def cascade_count(self) -> int:
        return self._shape[1]

    def constants(self, cascades: int | None = None) -> dict[str, int]:
        """Pipeline constants of wgsl/spectrum_surface.wgsl for the first ``cascades`` (None: all)."""
        return {"spectrum_cascades": self.cascade_count if cascades is None else cascades}

    # -- per frame ------------------------------------------------------------------------------

    def update(self, params, model: SpectrumModel | None = None) -> bool:
        """Make and upload h0 if ``params`` (a SpectrumParams) changed it; True when it did.
        ``model``: the sea of ``params`` if the caller made it already (spectrum.model_for's)."""
        key = _h0_key(params)
        if key == self._h0_params:
            # The twin follows the choppiness, which needs no new h0.
            self.model.params = dataclasses.replace(self.model.params, choppiness=params.choppiness)
            return False
        self.upload(model if model is not None else SpectrumModel(copy.deepcopy(params)))
        return True

    def upload(self, model: SpectrumModel) -> None:
        """Upload ``model``'s initial spectra (its cascades as they are: tests may edit them first)."""
        params = model.params
        shape = (params.resolution, params.cascades)
        if shape != self._shape:
            self._build(*shape)
        self.model = model
        n, cascades = shape
        self.device.queue.write_texture({"texture": self._modes}, mode_table(model).tobytes(),
                                        {"bytes_per_row": 2 * n * 16, "rows_per_image": n}, (2 * n, n, cascades))
        self._upload_live_columns()
        self._h0_params = _h0_key(params)
        self._recorded_state = None
        self._history = None

    def state(self, params, t: float, cascades: int | None = None, foam: Foam | None = None) -> tuple:
        """What the textures hold after an update to ``t`` (record() does nothing when it is this already)."""
        return (self.model.tick(t), float(params.choppiness), cascades or params.cascades, foam)

    def record(self, encoder, params, t: float, timer=None, cascades: int | None = None, foam: Foam | None = None,
               textures: dict | None = None) -> bool:
        """Record the update to time ``t`` into ``encoder``; nothing when the textures already hold it.

        ``cascades``: how many of the leading cascades to update (None: all); ``foam``: make the
        whitecaps texture too. Returns whether anything was recorded. ``timer`` (timing.PassTimer)
        times the compute pass. ``textures``: the spectrum textures to write, by TEXTURES key
        (given where the FFT does not own them: the registry's targets).
        """
        self.update(params)
        if textures is not None:
            self.use_textures(textures)
        if self._textures is None:
            raise ValueError("the spectrum FFT has no textures to write: give record() the registry's (textures=)")
        state = self.state(params, t, cascades, foam)
        if state == self._recorded_state:
            return False
        tick, choppiness, cascades, _ = state
        lattice_ticks = self._advance_history(encoder, params, t, cascades, foam) if foam is not None else []
        slots = np.zeros(len(lattice_ticks) + 1, dtype=np.dtype({"names": ["block"], "formats": [self._evolve_dtype],
                                                                 "itemsize": UNIFORM_OFFSET_ALIGNMENT}))
        slots["block"]["tick"] = [tick, *lattice_ticks]
        slots["block"]["choppiness"] = choppiness
        self.device.queue.write_buffer(self.evolve_uniforms, 0, slots.tobytes())
        breaking = {} if foam is None or foam.breaking.cascade is None else {foam.breaking.cascade: "fold only"}
        steps = [step for slot in range(1, len(slots)) for step in self._transform(slot, breaking)]
        # The foam is made on its one layer (the chunk samples no other): the breaking cascade's.
        foam_layer = None if foam is None else foam.breaking.cascade or 0
        if foam is not None and foam_layer != self._foam_layer:
            self._clear_foam_layer()
            self._foam_layer = foam_layer
        steps += self._transform(0, {c: "texels and foam" if c == foam_layer else "texels only" for c in range(cascades)})
        mip_chains = [(self.mip_pipeline, self._mip_groups, cascades)]
        if foam is not None:
            mip_chains.append((self.foam_mip_pipeline, self._foam_mip_groups[foam_layer], 1))
        steps.append((lambda cpass: self._record_mips(cpass, mip_chains), ()))
        record_compute_passes(encoder, self.name, steps, timer.writes(self.name) if timer is not None else None)
        self._recorded_state = state
        return True

    def _transform(self, slot: int, foam_steps: dict) -> list:
        """Evolve + FFT along z (wavenumber columns that hold waves), then along x, of the cascades
        (indices, consecutive) of ``foam_steps``, to the time of evolve slot ``slot``: level 0 of the
        textures and the foam as each one's foam step (a FOAM_STEPS key) says. Returns the steps
        (record their dispatches into a compute pass, the copies of their points after it)."""
        n = self.resolution

        def dispatches(step: str, over_columns: bool):
            def record(cpass):
                for c, foam_step in foam_steps.items():
                    cpass.set_pipeline(self._cascade_pipelines[c][step][foam_step])
                    cpass.set_bind_group(0, self._step_groups[step][c],
                                         [slot * UNIFORM_OFFSET_ALIGNMENT] if step == "columns_first" else [])
                    lines = self._live_column_counts[c] if over_columns else n
                    cpass.dispatch_workgroups(lines * per_line(step, n) // WORKGROUP)
            return record

        def copies(names):  # of each buffer stored to, the layers of the cascades that store to it
            made = []
            for name in names:
                layers = [c for c, foam_step in foam_steps.items() if name in self._copies and stores_to(name, foam_step)]
                if layers:
                    buffer, texture, level = self._copies[name]
                    side = n >> level
                    made.append(({"buffer": buffer, "offset": layers[0] * side * side * 16, "bytes_per_row": side * 16,
                                  "rows_per_image": side}, {"texture": texture, "mip_level": level, "origin": (0, 0, layers[0])},
                                 (side, side, len(layers))))
            return tuple(made)

        return [(dispatches(step, over_columns), copies(names)) for step, (over_columns, names) in STEPS.items()]

    def _record_mips(self, cpass, mip_chains: list) -> None:
        """Each (pipeline, its bind groups by level from FIRST_MIP, layers) of ``mip_chains``, level by level."""
        n = self.resolution
        for pipeline, groups, layers in mip_chains:
            cpass.set_pipeline(pipeline)
            for level, group in enumerate(groups, start=FIRST_MIP):
                size = -(-(n >> level) // MIP_WORKGROUP)
                cpass.set_bind_group(0, group)
                cpass.dispatch_workgroups(size, size, layers)

    def _advance_history(self, encoder, params, t: float, cascades: int, foam: Foam) -> list[int]:
        """Bring the foam history to ``t`` (foam.py): write the foam uniforms, clear the history when
        it starts afresh, and return the lattice ticks the pass must fold in, oldest first."""
        lattice = foam.lattice
        key = (self._h0_params, float(params.choppiness), cascades, foam)
        last = self._history[1] if self._history is not None and self._history[0] == key else None
        fresh, indices = lattice.steps_to(t, last)
        if fresh:
            encoder.clear_buffer(self._history_buffer)
        u = np.zeros((), dtype=struct_dtype("SpectrumFoam", "spectrum_foam.wgsl"))
        breaking = foam.breaking
        u["cascade"] = NO_CASCADE if breaking.cascade is None else breaking.cascade
        u["threshold"], u["ramp"] = breaking.threshold, breaking.ramp
        u["decay_now"], u["decay_step"] = lattice.decay_since(t), lattice.decay
        self.device.queue.write_buffer(self.foam_uniforms, 0, u.tobytes())
        self._history = (key, lattice.index(t))
        return [lattice.tick_of(i) for i in indices]

    # -- resources --------------------------------------------------------------------------------

    def _build(self, n: int, cascades: int) -> None:
        """Buffers and the transforms' own textures for ``cascades`` patches of ``n`` x ``n``; the
        spectrum textures (TARGETS) too where the FFT owns them."""
        device = self.device
        points = cascades * n * n
        storage = wgpu.BufferUsage.STORAGE
        self._modes = device.create_texture(label="spectrum modes", size=(2 * n, n, cascades), format="rgba32uint",
                                            usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST)
        # The points between the transforms' steps (POINTS): each stored to a buffer, copied into a texture.
        self._points_buffers = {stored: device.create_buffer(label=f"spectrum {stored}", size=points * 16,
                                                             usage=storage | wgpu.BufferUsage.COPY_SRC | wgpu.BufferUsage.COPY_DST)
                                for stored in POINTS}
        self._points_textures = {stored: device.create_texture(
            label=f"spectrum {loaded}", size=(n, n, cascades), format="rgba32float",
            usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST) for stored, loaded in POINTS.items()}
        # The texels of TEXEL_LEVELS, where they are stored to buffers: one per level, copied into it.
        self._texel_buffers = {} if not stores_texels_to_buffers(self.format) else {
            name: device.create_buffer(label=f"spectrum {name}", size=points * 16 >> 2 * level,
                                       usage=storage | wgpu.BufferUsage.COPY_SRC)
            for name, (_, level) in TEXEL_LEVELS.items()}
        self._live_columns = device.create_buffer(label="spectrum live columns", size=cascades * n * 4,
                                                  usage=storage | wgpu.BufferUsage.COPY_DST)
        self._history_buffer = device.create_buffer(label="spectrum foam history", size=points * 4,
                                                    usage=storage | wgpu.BufferUsage.COPY_DST)
        cascade_dtype = struct_dtype("SpectrumCascade", "spectrum_fft.wgsl")
        per_cascade = np.zeros(cascades, dtype=np.dtype({"names": ["block"], "formats": [cascade_dtype],
                                                          "itemsize": UNIFORM_OFFSET_ALIGNMENT}))
        per_cascade["block"]["cascade"] = np.arange(cascades)
        per_cascade["block"]["first"] = np.arange(cascades) * n
        of_cascade = device.create_buffer_with_data(data=per_cascade.tobytes(), usage=wgpu.BufferUsage.UNIFORM)
        self._cascade_blocks = [{"buffer": of_cascade, "offset": c * UNIFORM_OFFSET_ALIGNMENT, "size": cascade_dtype.itemsize}
                                for c in range(cascades)]
        self._resources = {
            "evolve": {"buffer": self.evolve_uniforms, "offset": 0, "size": self._evolve_dtype.itemsize},
            "modes": self._modes.create_view(dimension="2d-array"), "live_columns": self._live_columns,
            **self._points_buffers, **{loaded: self._points_textures[stored].create_view(dimension="2d-array")
                                       for stored, loaded in POINTS.items()},
            **self._texel_buffers, "foam": self.foam_uniforms, "history": self._history_buffer}
        # What each buffer a step stores to is copied into: (buffer, texture, mip level), the texels' given their textures.
        self._copies = {stored: (buffer, self._points_textures[stored], 0) for stored, buffer in self._points_buffers.items()}
        self._shape = (n, cascades)
        self._textures = None
        if self.own_textures:
            extent = (n, n, cascades)
            self.use_textures({key: dataclasses.replace(spec, format=self.format).create(device, extent)
                               for key, spec in zip(TEXTURES, TARGETS)})

    def use_textures(self, textures: dict) -> None:
        """Write ``textures`` (by TEXTURES key, each (N, N, cascades) with a full mip chain) from now
        on: their views and the bind groups that hold them (made again only for other textures)."""
        if self._textures is not None and all(self._textures[k] is textures[k] for k in TEXTURES):
            return
        n, cascades = self._shape
        for key, texture in textures.items():
            if tuple(texture.size) != (n, n, cascades) or texture.mip_level_count != n.bit_length():
                raise ValueError(f"spectrum {key} texture of {tuple(texture.size)} with {texture.mip_level_count} "
                                 f"mip levels: the sea needs ({n}, {n}, {cascades}) with {n.bit_length()}")
        self._textures = dict(textures)
        self.displacement, self.derivatives, self.foam = (textures[k] for k in TEXTURES)
        self.displacement_view, self.derivatives_view, self.foam_view = (
            textures[k].create_view(dimension="2d-array") for k in TEXTURES)

        def level(texture, index: int = 0):
            return texture.create_view(dimension="2d-array", base_mip_level=index, mip_level_count=1)

        if self._texel_buffers:
            resources = self._resources
            self._copies.update({name: (buffer, textures[TEXEL_LEVELS[name][0]], TEXEL_LEVELS[name][1])
                                 for name, buffer in self._texel_buffers.items()})
        else:
            resources = {**self._resources, **{name: level(textures[key], index) for name, (key, index) in TEXEL_LEVELS.items()}}
        self._step_groups = {step: [self.bindings.group(self.device, self._step_layouts[step],
                                                        {**resources, "of_cascade": block}, only=names)
                                    for block in self._cascade_blocks] for step, (_, names) in STEPS.items()}
        self._mip_groups = self._make_mip_groups("downsample", {"displacement": self.displacement,
                                                                "derivatives": self.derivatives})
        self._foam_mip_groups = [self._make_mip_groups("downsample_foam", {"foam": self.foam}, layer=c)
                                 for c in range(cascades)]
        self._foam_layer = None  # new textures hold 0
        self._recorded_state = None

    def _clear_foam_layer(self) -> None:
        """Zero every mip level of the foam texture's layer that held the foam (a new sea breaks on another)."""
        if self._foam_layer is None:
            return
        for level in range(self.foam.mip_level_count):
            size = self.resolution >> level
            row = size * TEXEL_BYTES[self.format]
            self.device.queue.write_texture({"texture": self.foam, "mip_level": level, "origin": (0, 0, self._foam_layer)},
                                            bytes(row * size), {"bytes_per_row": row, "rows_per_image": size}, (size, size, 1))

    def _upload_live_columns(self) -> None:
        """Each cascade's wavenumber columns (kx) that hold a wave, padded to whole workgroups by
        repeating the last (recomputed to the same values); the along-z points' buffers are cleared so
        that the others read zero (each step copies whole layers)."""
        n = self.model.params.resolution
        lines = WORKGROUP // math.gcd(WORKGROUP, n // FIRST_RADIX)  # columns a dispatch's count is a multiple of
        table = np.zeros((len(self.model.cascades), n), dtype=np.uint32)
        self._live_column_counts = []
        for c in self.model.cascades:
            live = np.flatnonzero(c.live.any(axis=0))  # c.live is [kz][kx]
            if len(live) == 0:
                live = np.array([0])
            count = -(-len(live) // lines) * lines
            table[c.index, :count] = np.concatenate([live, np.full(count - len(live), live[-1])])
            self._live_column_counts.append(count)
        self.device.queue.write_buffer(self._live_columns, 0, table.tobytes())
        self._cascade_pipelines = [self._fft_pipelines(n, live_blocks(c, n)) for c in self.model.cascades]
        zeros = np.zeros((len(self.model.cascades), n, n, 4), dtype=np.float32).tobytes()
        for stored in ("along_z_a_out", "along_z_b_out"):
            self.device.queue.write_buffer(self._points_buffers[stored], 0, zeros)

    def _fft_pipelines(self, n: int, blocks: int) -> dict:
        """The transforms' steps by foam step, for N = ``n`` and ``blocks`` live blocks, made once
        each (a few distinct values: the patches but the finest end their bands alike). Only the
        last step tells the frame with foam from the frame without."""
        key = (n, blocks)
        if key not in self._pipelines:
            device = self.device
            if n not in self._modules:
                self._modules[n] = device.create_shader_module(label=f"spectrum fft {n}", code=fft_source(n, self.format))
            pipelines = {}
            for step in STEPS:
                layout = device.create_pipeline_layout(bind_group_layouts=[self._step_layouts[step]])
                made = {}
                for foam_step in FOAM_STEPS:
                    own = foam_step if step == "rows_second" or foam_step == "fold only" else "texels only"
                    if own not in made:
                        made[own] = device.create_compute_pipeline(
                            label=f"spectrum {step} {n} ({blocks} blocks, {own})", layout=layout,
                            compute={"module": self._modules[n], "entry_point": step,
                                     "constants": {"live_blocks": blocks, "foam_step": FOAM_STEPS[own]}})
                    pipelines.setdefault(step, {})[foam_step] = made[own]
            self._pipelines[key] = pipelines
        return self._pipelines[key]

    def _make_mip_groups(self, entry: str, textures: dict, layer: int | None = None) -> list:
        """One bind group of mip entry point ``entry`` per mip level from FIRST_MIP: each of
        ``textures`` (by its binding's name) as views of one level, the level above sampled and this
        one as a storage texture, of every layer or only ``layer``."""
        layers = {} if layer is None else {"base_array_layer": layer, "array_layer_count": 1}

        def level_view(texture, level: int):
            return texture.create_view(dimension="2d-array", base_mip_level=level, mip_level_count=1, **layers)

        return [self.mip_bindings.group(self.device, self._mip_layouts[entry], {
            key: view for name, texture in textures.items()
            for key, view in ((f"{name}_above", level_view(texture, level - 1)), (name, level_view(texture, level)))
        }, label=f"spectrum {entry} {level}", only=mip_entry_bindings(entry))
            for level in range(FIRST_MIP, self.displacement.mip_level_count)]
