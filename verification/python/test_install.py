"""`cmake --install` puts the module into <prefix>/<TUBEMPC_PYTHON_INSTALL_DIR>, importable from
there alone (not from the build tree)."""
import os
import pathlib
import subprocess
import sys

import pytest


def test_the_installed_module_imports(tmp_path):
    build = os.environ.get("TUBEMPC_BINARY_DIR")
    site = os.environ.get("TUBEMPC_PYTHON_INSTALL_DIR")
    if not build or not site:
        pytest.skip("run by CTest (TUBEMPC_BINARY_DIR, TUBEMPC_PYTHON_INSTALL_DIR)")
    cmake = os.environ.get("CMAKE_COMMAND", "cmake")
    prefix = tmp_path / "prefix"
    subprocess.run([cmake, "--install", build, "--prefix", str(prefix)], check=True, capture_output=True)
    package = prefix / site / "tubempc"
    assert (package / "__init__.py").is_file()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(prefix / site)
    p = subprocess.run([sys.executable, "-c", "import tubempc; print(tubempc.__file__); print(len(tubempc.formulations()))"],
                       capture_output=True, text=True, env=env, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    where, count = p.stdout.split()
    assert pathlib.Path(where).resolve().parent == package.resolve() and int(count) >= 7
