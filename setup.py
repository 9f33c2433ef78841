"""Builds the ofnav Python package with the project's CMake build (pyproject.toml).

The extension ofnav._core is built by CMake (python/CMakeLists.txt) in build-pip/, and the
package CMake assembles there (the pure-Python files, _core and the shipped model) is what the
wheel holds. CMAKE_BUILD_PARALLEL_LEVEL sets the build's jobs (default 2).
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = ROOT / "build-pip"
        configure = ["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                     f"-DPython_EXECUTABLE={sys.executable}", "-DOFNAV_BUILD_TESTS=OFF",
                     "-DOFNAV_BUILD_BENCHMARKS=OFF", "-DOFNAV_INSTALL=OFF",
                     "-DOFNAV_WITH_TORCH=OFF"]
        if shutil.which("ccache"):
            configure.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
        subprocess.run(configure, check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2")
        subprocess.run(["cmake", "--build", str(build), "--target", "ofnav_python", "-j", jobs],
                       check=True)
        package = build / "python" / "ofnav"
        destination = Path(self.build_lib) / "ofnav"
        destination.mkdir(parents=True, exist_ok=True)
        for item in package.iterdir():
            target = destination / item.name
            if item.is_dir():
                shutil.copytree(item, target, dirs_exist_ok=True)
            else:
                shutil.copy2(item, target)


setup(ext_modules=[Extension("ofnav._core", sources=[])], cmdclass={"build_ext": CMakeBuild},
      # setuptools' own staging stays out of build/, the CMake build folder.
      options={"build": {"build_base": "build-pip/setuptools"}, "egg_info": {"egg_base": "build-pip"}})
