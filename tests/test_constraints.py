"""constraints.txt, the pinned versions both Quick start commands install, must stay in step
with pyproject.toml: every dependency pinned, every pin inside its declared range, and the
environment running these tests installed from it."""

from __future__ import annotations

import tomllib
from importlib.metadata import PackageNotFoundError, version

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from tests.conftest import ROOT


def declared() -> list[Requirement]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    lines = list(project["dependencies"])
    for extra in project["optional-dependencies"].values():
        lines += extra
    return [Requirement(line) for line in lines]


def pins() -> dict[str, str]:
    """Name -> pinned version, for the pins whose marker holds on this machine."""
    found: dict[str, str] = {}
    for raw in (ROOT / "constraints.txt").read_text(encoding="utf-8").splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        requirement = Requirement(line)
        if requirement.marker and not requirement.marker.evaluate():
            continue
        (spec,) = requirement.specifier
        assert spec.operator == "==", f"constraints.txt: {line!r} is not an exact pin"
        found[canonicalize_name(requirement.name)] = spec.version
    return found


def test_every_declared_dependency_is_pinned_inside_its_range() -> None:
    pinned = pins()
    for requirement in declared():
        name = canonicalize_name(requirement.name)
        assert name in pinned, f"{requirement.name} is in pyproject.toml but not pinned"
        assert requirement.specifier.contains(pinned[name], prereleases=True), (
            f"constraints.txt pins {name}=={pinned[name]}, outside pyproject's {requirement}"
        )


def test_this_environment_was_installed_from_the_pins() -> None:
    checked = 0
    for name, pinned in pins().items():
        try:
            installed = version(name)
        except PackageNotFoundError:
            continue  # an extra this environment did not install (bench)
        checked += 1
        assert installed == pinned, (
            f"{name} {installed} is installed but constraints.txt pins {pinned}: reinstall "
            "with `pip install -c constraints.txt ...`, or refresh the pins (CONTRIBUTING.md)"
        )
    assert checked >= 30  # the core, dev tools and their dependencies at the least


def test_major_versions_known_to_break_are_bounded() -> None:
    for requirement in declared():
        if canonicalize_name(requirement.name) in {"pydantic", "ortools"}:
            assert any(spec.operator == "<" for spec in requirement.specifier), requirement
