"""The installed package: importable, versioned, typed."""

from importlib import metadata, resources

import auv


def test_version_matches_distribution_metadata() -> None:
    assert auv.__version__ == metadata.version("auv")
    parts = auv.__version__.split(".")
    assert len(parts) == 3 and all(p.isdigit() for p in parts)


def test_package_ships_type_information() -> None:
    files = {p.name for p in resources.files("auv").iterdir()}
    assert {"py.typed", "_auv.pyi", "__init__.py"} <= files
