"""Shared pytest fixtures."""

# --- nuScenes fixture (tests/nuscenes_fixture.py): written once per session with its index
import pytest


def _nuscenes_with_index(root, nuscenes_timing: bool = False):
    import warnings

    from nuscenes_fixture import write_nuscenes_fixture
    from uad.data.nuscenes.index import build_index
    from uad.data.nuscenes.index_io import default_index_path, save_index

    root = write_nuscenes_fixture(root, nuscenes_timing=nuscenes_timing)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # scene-0103 has no CAN bus on purpose
        index = build_index(root, "v1.0-mini", progress=False)
    save_index(index, default_index_path(root, "v1.0-mini"), root, "v1.0-mini")
    return root


@pytest.fixture(scope="session")
def nuscenes_root(tmp_path_factory):
    """A tiny nuScenes install in the official layout with its compact index next to it."""
    return _nuscenes_with_index(tmp_path_factory.mktemp("nuscenes"))


@pytest.fixture(scope="session")
def nuscenes_timed_root(tmp_path_factory):
    """The same install with nuScenes' timing: keyframes 0.45-0.55 s apart, cameras before the LiDAR."""
    return _nuscenes_with_index(tmp_path_factory.mktemp("nuscenes_timed"), nuscenes_timing=True)
