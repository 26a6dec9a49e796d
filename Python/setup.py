"""pip install of the tubevote Python package without network or scikit-build:

    pip install --no-build-isolation --no-index ./Python

The extension is built by the project's CMake, in the build folder named by
TUBEVOTE_BUILD_DIR (default: ../build, configured there first if it has no
CMakeCache.txt): only its `_core` target is built, then the package folder
<build>/python/tubevote (the extension and the .py files) is what gets
installed. See Documentation/Python.md.
"""
import os
import shutil
import subprocess
import sys

from setuptools import Distribution, setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.dirname(HERE)


class CMakeBuildPy(build_py):
    """Builds `_core` with CMake, then copies <build>/python/tubevote into the build tree."""

    def run(self):
        build = os.path.abspath(os.environ.get("TUBEVOTE_BUILD_DIR", os.path.join(TOP, "build")))
        if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
            subprocess.check_call(["cmake", "-S", TOP, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                                   "-DPython3_EXECUTABLE=" + sys.executable])
        jobs = str(os.cpu_count() or 1)
        subprocess.check_call(["cmake", "--build", build, "--target", "_core", "-j", jobs])
        package = os.path.join(build, "python", "tubevote")
        target = os.path.join(self.build_lib, "tubevote")
        os.makedirs(target, exist_ok=True)
        for name in os.listdir(package):
            if name.endswith(".py") or name.endswith(".so"):
                shutil.copy2(os.path.join(package, name), os.path.join(target, name))


class BinaryDistribution(Distribution):
    """The package holds a compiled extension: a platform wheel, installed in platlib."""

    def has_ext_modules(self):
        return True

    def has_pure_modules(self):
        return True  # so that build_py (CMakeBuildPy) runs


setup(
    name="tubevote",
    version="0.1.0",
    description="Centerlines, radii and branching graphs of tubular shapes (TubeVote's pipeline)",
    license="Apache-2.0",
    packages=[],  # copied from the CMake build by CMakeBuildPy
    cmdclass={"build_py": CMakeBuildPy},
    distclass=BinaryDistribution,
    # numpy: Debian's python3-numpy (no PyPI here), not declared so that an offline
    # `pip install --no-index` does not look for it.
    zip_safe=False,
    python_requires=">=3.8",
)
