"""The project's two maps, for the service's cores (dispatcher, traffic manager, gate) to plan on."""
import pytest

from mailbot_perception.maps import load_map, maps_dir


@pytest.fixture
def analogue():
    return load_map(maps_dir() / "analogue.yaml")


@pytest.fixture
def tunnels():
    return load_map(maps_dir() / "tunnels.yaml")
