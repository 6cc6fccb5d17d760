"""Builds the extension airsusp._core with the project's CMake for pip (see pyproject.toml).

The build tree is build/pip (kept between installs, so a second install only relinks);
AIRSUSP_CMAKE_ARGS adds arguments to its configuration; AIRSUSP_BUILD_JOBS sets the
parallel jobs (2 by default).
"""

import os
import pathlib
import shlex
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeExtension(Extension):
    def __init__(self, name: str) -> None:
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext: Extension) -> None:
        build_dir = ROOT / "build" / "pip"
        configure = [
            "cmake", "-S", str(ROOT), "-B", str(build_dir),
            "-DCMAKE_BUILD_TYPE=Release",
            "-DAIRSUSP_BUILD_PYTHON=ON",
            "-DAIRSUSP_BUILD_TESTS=OFF",
            "-DAIRSUSP_BUILD_BENCH=OFF",
            f"-DPython3_EXECUTABLE={sys.executable}",
            *shlex.split(os.environ.get("AIRSUSP_CMAKE_ARGS", "")),
        ]
        jobs = os.environ.get("AIRSUSP_BUILD_JOBS", "2")
        subprocess.run(configure, check=True)
        subprocess.run(
            ["cmake", "--build", str(build_dir), "--target", "airsusp_python", "-j", jobs],
            check=True,
        )
        file_name = pathlib.Path(self.get_ext_filename(ext.name)).name
        built = build_dir / "python" / "airsusp" / file_name
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        self.copy_file(str(built), str(target))


(ROOT / "build").mkdir(exist_ok=True)
setup(
    ext_modules=[CMakeExtension("airsusp._core")],
    cmdclass={"build_ext": CMakeBuild},
    options={"egg_info": {"egg_base": "build"}},
)
