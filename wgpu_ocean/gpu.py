"""Adapter and device choice: the one place that knows which GPU we run on and what it offers.

The best adapter is the one a user would pick: a discrete GPU, then an integrated one, then
anything else, with software Vulkan (Mesa lavapipe) last, and native backends (Vulkan, Metal,
D3D12) before OpenGL. ``--adapter gpu|cpu`` or ``WGPU_OCEAN_ADAPTER`` forces a kind.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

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
_BACKEND_RANK = {"Vulkan": 0, "Metal": 0, "D3D12": 0, "OpenGL": 1}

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
    adapters = list(wgpu.gpu.enumerate_adapters_sync())
    if not adapters:
        raise AdapterError(f"no WebGPU adapter found: {INSTALL_HINT}")
    if preference == "gpu":
        adapters = [a for a in adapters if not _is_cpu(a)]
    elif preference == "cpu":
        adapters = [a for a in adapters if _is_cpu(a)]
    if not adapters:
        raise AdapterError(f"no {preference.upper()} adapter found (use --adapter auto to take any); {INSTALL_HINT}")
    adapters.sort(
        key=lambda a: (_TYPE_RANK.get(a.info["adapter_type"], 3), _BACKEND_RANK.get(a.info["backend_type"], 2))
    )
    return adapters[0]


def create_context(preference: str | None = None) -> GpuContext:
    adapter = choose_adapter(preference)
    features = [f for f in OPTIONAL_FEATURES if f in adapter.features]
    device = adapter.request_device_sync(required_features=features, label="wgpu-ocean")
    return GpuContext(adapter=adapter, device=device, features=frozenset(features))
