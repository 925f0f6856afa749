import pytest

from wgpu_ocean.gpu import create_context


@pytest.fixture(scope="session")
def gpu():
    """One device for the whole run (the best adapter: lavapipe on CI)."""
    return create_context()
