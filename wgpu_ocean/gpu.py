"""Adapter and device choice: the one place that knows which GPU we run on and what it offers.

The best adapter is the one a user would pick: a discrete GPU, then an integrated one, then
anything else, with software Vulkan (Mesa lavapipe) last. Only native backends (Vulkan, Metal,
D3D12) are taken: wgpu's OpenGL backend cannot translate the renderer's shaders (a textureLoad
from a depth texture has no GLSL form), and where the Vulkan driver is missing it is all that is
left, so taking it meant a pipeline error many lines long instead of the hint to install one.
``--adapter gpu|cpu`` or ``WGPU_OCEAN_ADAPTER`` forces a kind.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import wgpu

ADAPTER_ENV = "WGPU_OCEAN_ADAPTER"
ADAPTER_CHOICES = ("auto", "gpu", "cpu")

# Optional features the renderer uses when present; each has a fallback.
OPTIONAL_FEATURES = (
    "clip-distances",  # hardware clipping of local reflections/refractions (else discard)
    "polygon-mode-line",  # wireframe debug views
    "timestamp-query",  # per-pass GPU times
    "float32-filterable",
)

_TYPE_RANK = {"DiscreteGPU": 0, "IntegratedGPU": 1, "VirtualGPU": 2, "Unknown": 3, "CPU": 4}
NATIVE_BACKENDS = ("Vulkan", "Metal", "D3D12")
INSTANCE_BACKENDS = ("Vulkan", "Metal", "DX12")  # the same, as wgpu-native's instance names them
_instance_is_ours = False  # own_the_instance() was called: this process's wgpu is the renderer's alone

INSTALL_HINT = (
    "install a Vulkan driver; without a GPU use Mesa's software one: "
    "sudo apt-get install -y mesa-vulkan-drivers libvulkan1"
)


class AdapterError(RuntimeError):
    """No adapter, or none of the kind asked for."""


@dataclass
class GpuContext:
    adapter: wgpu.GPUAdapter
    device: wgpu.GPUDevice
    features: frozenset[str]

    @property
    def description(self) -> str:
        info = self.adapter.info
        return f"{info['device']} ({info['adapter_type']}, {info['backend_type']})"

    def has(self, feature: str) -> bool:
        return feature in self.features


def _is_cpu(adapter) -> bool:
    return adapter.info["adapter_type"] == "CPU"


def choose_adapter(preference: str | None = None):
    """The adapter to use for ``preference`` ("auto", "gpu" or "cpu"; None reads the environment)."""
    preference = (preference or os.environ.get(ADAPTER_ENV) or "auto").lower()
    if preference not in ADAPTER_CHOICES:
        raise AdapterError(
            f"adapter preference {preference!r} is not allowed: choose one of {', '.join(ADAPTER_CHOICES)}"
        )
    found = list(wgpu.gpu.enumerate_adapters_sync())
    adapters = [a for a in found if a.info["backend_type"] in NATIVE_BACKENDS]
    if not adapters:
        only = f" (only {', '.join(sorted({a.info['backend_type'] for a in found}))}, which cannot run the renderer's shaders)" if found else ""
        raise AdapterError(f"no Vulkan, Metal or D3D12 adapter found{only}: {INSTALL_HINT}")
    if preference == "gpu":
        adapters = [a for a in adapters if not _is_cpu(a)]
    elif preference == "cpu":
        adapters = [a for a in adapters if _is_cpu(a)]
    if not adapters:
        raise AdapterError(f"no {preference.upper()} adapter found (use --adapter auto to take any); {INSTALL_HINT}")
    adapters.sort(key=lambda a: _TYPE_RANK.get(a.info["adapter_type"], 3))
    return adapters[0]


def private_runtime_dir() -> None:
    """Give the process an XDG_RUNTIME_DIR where it has none that works: the Vulkan loader and
    lavapipe's window-system code print "XDG_RUNTIME_DIR is invalid" several times on every
    start otherwise: noise in library use, and more than the one line an error gets in the CLI
    (scripts/setup.sh does the same for the tests). Called before the first adapter is asked for."""
    current = os.environ.get("XDG_RUNTIME_DIR")
    if current and os.path.isdir(current) and os.access(current, os.W_OK | os.X_OK):
        return
    folder = Path(tempfile.gettempdir()) / f"wgpu-ocean-runtime-{os.getuid() if hasattr(os, 'getuid') else 0}"
    try:
        folder.mkdir(mode=0o700, exist_ok=True)
    except OSError:
        return  # nowhere to make one: the warnings are all that is lost
    os.environ["XDG_RUNTIME_DIR"] = str(folder)


def own_the_instance() -> None:
    """For a process of the renderer's own (the command line): its wgpu instance, made once a process,
    then opens only the native backends. Asking the OpenGL backend for its adapters starts EGL, about
    0.25 s of every start on lavapipe, for an adapter choose_adapter never takes; a library leaves the
    instance to its host, whose other wgpu users may want it all."""
    global _instance_is_ours
    _instance_is_ours = True


def _native_instance() -> None:
    from wgpu.backends.wgpu_native.extras import set_instance_extras

    with contextlib.suppress(RuntimeError):  # the instance is made already: it stays as it is
        set_instance_extras(backends=INSTANCE_BACKENDS)


def create_context(preference: str | None = None) -> GpuContext:
    from . import cffi_types

    private_runtime_dir()
    cffi_types.warm()  # wgpu-py's C types, parsed at once (seconds, one by one)
    if _instance_is_ours:
        _native_instance()
    adapter = choose_adapter(preference)
    features = [f for f in OPTIONAL_FEATURES if f in adapter.features]
    device = adapter.request_device_sync(required_features=features, label="wgpu-ocean")
    return GpuContext(adapter=adapter, device=device, features=frozenset(features))
