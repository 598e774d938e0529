"""The pip build of the backsub Python package: the project's CMake build makes the extension
(backsub._core) and assembles the package in <build>/python/backsub; this copies it into the
wheel. BACKSUB_CMAKE_BUILD_DIR names a build folder to use (an existing, configured one is built
incrementally); without it the build goes to build/pip under the source tree. docs/python.md
says how to make a wheel."""

import os
import re
import shutil
import subprocess
import sys

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

HERE = os.path.dirname(os.path.abspath(__file__))


def version():
    # The one declaration: CMakeLists.txt's project(VERSION).
    with open(os.path.join(HERE, "CMakeLists.txt"), encoding="utf-8") as f:
        return re.search(r"project\(backsub VERSION ([0-9.]+)", f.read()).group(1)


class CMakeBuild(build_py):
    def run(self):
        build = os.environ.get("BACKSUB_CMAKE_BUILD_DIR") or os.path.join(HERE, "build", "pip")
        if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
            subprocess.run(["cmake", "-S", HERE, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                            f"-DBACKSUB_PYTHON={sys.executable}", "-DBACKSUB_BUILD_TESTS=OFF",
                            "-DBACKSUB_BUILD_BENCH=OFF", "-DBACKSUB_BUILD_APPS=OFF",
                            "-DCMAKE_INTERPROCEDURAL_OPTIMIZATION=OFF"], check=True)
        jobs = str(os.cpu_count() or 2)
        subprocess.run(["cmake", "--build", build, "-j", jobs, "--target", "backsub_python",
                        "backsub_python_stub"], check=True)
        package = os.path.join(build, "python", "backsub")
        target = os.path.join(self.build_lib, "backsub")
        os.makedirs(target, exist_ok=True)
        for name in os.listdir(package):
            if name.endswith((".py", ".pyi", ".so", ".typed", ".json")):  # .json: manifest.json
                shutil.copy2(os.path.join(package, name), target)


class WithExtension(Distribution):
    def has_ext_modules(self):  # a platform wheel: the package holds a compiled module
        return True


# setuptools' own scratch (build/lib, the egg-info) under build/setuptools, beside CMake's trees.
scratch = os.path.join("build", "setuptools")
os.makedirs(os.path.join(HERE, scratch), exist_ok=True)
setup(version=version(), packages=["backsub"], package_dir={"": "python"}, distclass=WithExtension,
      cmdclass={"build_py": CMakeBuild}, zip_safe=False,
      options={"build": {"build_base": scratch}, "egg_info": {"egg_base": scratch}})
