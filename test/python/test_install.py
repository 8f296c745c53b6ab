"""`cmake --install` puts a package that `import fcgrasp` finds from any folder, with no pip
step and no PYTHONPATH: the prefix's lib/pythonX.Y/site-packages is the user site of a
`--prefix ~/.local` install. The README's Python example runs against it."""
import os
import re
import subprocess
import sys

import pytest


def readme_example(source_dir):
    with open(os.path.join(source_dir, "README.md")) as f:
        text = f.read()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "README.md has no ```python block"
    return blocks[0]


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(prefix, env): the build tree installed as a user's ~/.local, and the environment in which
    a plain `python3` finds the module there (no PYTHONPATH)."""
    build = os.environ["FCGRASP_BUILD_DIR"]
    cmake = os.environ.get("FCGRASP_CMAKE", "cmake")
    prefix = tmp_path_factory.mktemp("home") / ".local"
    done = subprocess.run([cmake, "--install", build, "--prefix", str(prefix)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONUSERBASE"] = str(prefix)  # what ~/.local is to a user
    return prefix, env


def test_installed_module_runs_the_readme_example(tmp_path, source_dir, installed):
    prefix, env = installed
    version = f"python{sys.version_info.major}.{sys.version_info.minor}"
    package = prefix / "lib" / version / "site-packages" / "fcgrasp"
    assert (package / "__init__.pyi").is_file() and (package / "py.typed").is_file()

    # A scratch folder with the mug where the README's example expects it.
    scratch = tmp_path / "scratch"
    (scratch / "data").mkdir(parents=True)
    os.symlink(os.path.join(source_dir, "data", "025_mug.ply"), scratch / "data" / "025_mug.ply")
    code = readme_example(source_dir) + "\nprint('FCGRASP_FROM', fcgrasp.__file__)\n"
    done = subprocess.run([sys.executable, "-c", code], cwd=scratch, env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    origin = done.stdout.split("FCGRASP_FROM ")[-1].strip()
    assert origin.startswith(str(package)), origin
    assert "force closure" in done.stdout, done.stdout


def test_installed_module_runs_the_python_example(tmp_path, source_dir, installed):
    # examples/python/plan_file.py, which docs/python.md quotes, against an installed prefix.
    _, env = installed
    example = os.path.join(source_dir, "examples", "python", "plan_file.py")
    mug = os.path.join(source_dir, "data", "025_mug.ply")
    urdf = os.path.join(source_dir, "data", "hands", "allegro_left.urdf")
    for args, grasps in (([mug], 5), ([mug, "--grasps", "2", "--hand", urdf], 2)):
        done = subprocess.run([sys.executable, example, *args], cwd=tmp_path, env=env,
                              capture_output=True, text=True, timeout=120)
        assert done.returncode == 0, done.stdout + done.stderr
        assert done.stdout.count("exact: force closure") == grasps, done.stdout
    done = subprocess.run([sys.executable, example, "missing.ply"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and "missing.ply" in done.stderr


def test_the_ros_message_package_of_the_same_name_merges(tmp_path):
    # catkin installs the generated messages as a package `fcgrasp` (msg/, srv/, cfg/) with an
    # empty __init__.py; after the module on sys.path, its subpackages import through the module.
    ros = tmp_path / "ros_python" / "fcgrasp"
    (ros / "msg").mkdir(parents=True)
    (ros / "__init__.py").write_text("")
    (ros / "msg" / "__init__.py").write_text("class GraspContact:\n    pass\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([os.environ["PYTHONPATH"], str(tmp_path / "ros_python")])
    code = "import fcgrasp, fcgrasp.msg; print(fcgrasp.plan.__name__, fcgrasp.msg.GraspContact)"
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert "plan" in done.stdout and "GraspContact" in done.stdout
