import pytest

from wgpu_ocean.gpu import create_context


def pytest_addoption(parser):
    parser.addoption("--update-references", action="store_true",
                     help="rewrite tests/reference/*.png from this checkout's renders (an intended change of look)")


@pytest.fixture(scope="session")
def gpu():
    """One device for the whole run (the best adapter: lavapipe on CI)."""
    return create_context()


@pytest.fixture(scope="session")
def update_references(request) -> bool:
    return request.config.getoption("--update-references")
