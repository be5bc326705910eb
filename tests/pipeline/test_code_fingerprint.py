"""Code fingerprints: the sources a module pulls in, hashed by content only."""

import shutil
import subprocess
import sys
import textwrap

import pytest

from hri_pipeline.pipeline import code_fingerprint
from hri_pipeline.pipeline.code_fingerprint import VERSION_ENTRY, changed_entries, fingerprints, target_modules
from tests.conftest import REPO, subprocess_env


def write_package(root, name, controller_gain="3.0"):
    package = root / name
    package.mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "skill.py").write_text(textwrap.dedent(f"""
        import math
        from {name}.control import gain
        def run():
            from .noise import jitter  # a lazy, relative import counts too
            return gain() + jitter() + math.pi
    """))
    (package / "control.py").write_text(f"def gain():\n    return {controller_gain}\n")
    (package / "noise.py").write_text("def jitter():\n    return 0.0\n")
    (package / "unused.py").write_text("X = 1\n")
    return package


@pytest.fixture
def fake_packages(tmp_path, monkeypatch):
    monkeypatch.syspath_prepend(str(tmp_path))
    code_fingerprint.cache_clear()
    yield tmp_path
    code_fingerprint.cache_clear()


def test_a_module_is_fingerprinted_with_what_it_imports_of_its_package(fake_packages):
    write_package(fake_packages, "fp_one")
    found = fingerprints(["fp_one.skill"], package="fp_one")
    assert set(found) == {VERSION_ENTRY, "fp_one.skill", "fp_one.control", "fp_one.noise"}
    assert "fp_one.unused" not in found and "math" not in found


def test_an_edited_controller_changes_its_own_fingerprint_only(fake_packages):
    write_package(fake_packages, "fp_two")
    before = fingerprints(["fp_two.skill"], package="fp_two")
    (fake_packages / "fp_two" / "control.py").write_text("def gain():\n    return 3.5\n")
    assert fingerprints(["fp_two.skill"], package="fp_two") == before  # cached for the process
    code_fingerprint.cache_clear()
    after = fingerprints(["fp_two.skill"], package="fp_two")
    assert changed_entries(before, after) == ["fp_two.control"]


def test_the_same_sources_elsewhere_give_the_same_hashes(fake_packages, tmp_path_factory):
    package = write_package(fake_packages, "fp_three")
    elsewhere = tmp_path_factory.mktemp("elsewhere")
    shutil.copytree(package, elsewhere / "fp_three")
    (elsewhere / "fp_three" / "control.py").write_bytes(b"def gain():\r\n    return 3.0\r\n")  # a Windows checkout
    here = {k: code_fingerprint.source_hash(k) for k in ("fp_three.skill", "fp_three.control")}
    sys.modules.pop("fp_three", None)
    sys.path.insert(0, str(elsewhere))
    try:
        code_fingerprint.cache_clear()
        there = {k: code_fingerprint.source_hash(k) for k in ("fp_three.skill", "fp_three.control")}
    finally:
        sys.path.remove(str(elsewhere))
        sys.modules.pop("fp_three", None)
    assert here == there


def test_another_process_computes_the_same_fingerprint():
    modules = ["hri_pipeline.skills.goto_pose", "hri_pipeline.pipeline.sampling"]
    script = f"from hri_pipeline.pipeline.code_fingerprint import fingerprints; print(sorted(fingerprints({modules!r}).items()))"
    other = subprocess.run([sys.executable, "-c", script], cwd=REPO, capture_output=True, text=True, timeout=120,
                           env=subprocess_env(PYTHONPATH=str(REPO)), check=True)
    assert other.stdout.strip() == str(sorted(fingerprints(modules).items()))


def test_targets_resolve_to_their_defining_modules_and_libraries_to_versions():
    data = {"world": {"_target_": "hri_pipeline.sim.soccer.SoccerWorld"}, "skill": {"_target_": "hri_pipeline.skills.goto_pose.GotoPose"}}
    found = fingerprints(target_modules(data))
    for module in ("hri_pipeline.skills.goto_pose", "hri_pipeline.skills.pose_control", "hri_pipeline.sim.soccer",
                   "hri_pipeline.sim.noise", "hri_pipeline.sim.diff_drive"):
        assert module in found
    assert target_modules({"_target_": "hri_pipeline.models.M5ModelTree"}) == ["hri_pipeline.models.model_tree"]
    sklearn = fingerprints(target_modules({"_target_": "sklearn.tree.DecisionTreeClassifier"}))
    import sklearn as library

    assert sklearn == {VERSION_ENTRY: code_fingerprint.hri_pipeline.__version__, "sklearn.__version__": library.__version__}


def test_a_data_file_a_module_names_is_part_of_its_fingerprint(fake_packages):
    """A robot description loaded by a path relative to the module's package counts as code."""
    package = fake_packages / "fp_data" / "sim"
    (package / "assets").mkdir(parents=True)
    (fake_packages / "fp_data" / "__init__.py").write_text("")
    (package / "__init__.py").write_text("")
    (package / "world.py").write_text('URDF = ("fp_data.sim", "assets/arm.urdf")\nOTHER = "not/a/file.urdf"\n')
    (package / "assets" / "arm.urdf").write_text("<robot mass='1.0'/>\n")
    before = fingerprints(["fp_data.sim.world"], package="fp_data")
    assert set(before) == {VERSION_ENTRY, "fp_data.sim.world", "fp_data.sim/assets/arm.urdf"}
    (package / "assets" / "arm.urdf").write_text("<robot mass='2.0'/>\n")
    code_fingerprint.cache_clear()
    assert changed_entries(before, fingerprints(["fp_data.sim.world"], package="fp_data")) == ["fp_data.sim/assets/arm.urdf"]


def test_the_powercube_world_carries_its_robot_description():
    assert "hri_pipeline.sim/assets/powercube/powercube_2dof.urdf" in fingerprints(["hri_pipeline.sim.arm"])
    assert not [entry for entry in fingerprints(["hri_pipeline.sim.soccer"]) if "/" in entry]
