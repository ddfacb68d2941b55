"""pip install --no-build-isolation . : builds the Python module `meshemd` with CMake (the same
build as `cmake -DMESHEMD_BUILD_PYTHON=ON`, only the module's target) for the interpreter
that runs pip, and installs it into that interpreter's site-packages. Needs Debian's cmake,
pybind11-dev, python3-numpy and the library's dependencies (scripts/setup.sh); no network."""
import os
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        out_dir = os.path.abspath(os.path.dirname(self.get_ext_fullpath(ext.name)))
        build_dir = os.path.abspath(os.path.join(self.build_temp, "cmake"))
        os.makedirs(build_dir, exist_ok=True)
        source = os.path.dirname(os.path.abspath(__file__))
        subprocess.run(["cmake", "-S", source, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                        "-DMESHEMD_BUILD_PYTHON=ON", "-DMESHEMD_BUILD_TESTS=OFF", "-DMESHEMD_BUILD_BENCHMARKS=OFF",
                        "-DMESHEMD_BUILD_EXAMPLES=OFF", f"-DMESHEMD_PYTHON_EXECUTABLE={sys.executable}"], check=True)
        subprocess.run(["cmake", "--build", build_dir, "--target", "meshemd_python", "-j", "2"], check=True)
        built = os.path.join(build_dir, "python", os.path.basename(self.get_ext_fullpath(ext.name)))
        os.makedirs(out_dir, exist_ok=True)
        self.copy_file(built, self.get_ext_fullpath(ext.name))


setup(
    name="meshemd",
    version="0.1.0",
    description="Empirical Mode Decomposition of triangle meshes (Hu, Wang, Qin 2014) on NumPy arrays",
    license="MIT",
    ext_modules=[Extension("meshemd", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    install_requires=["numpy"],
    python_requires=">=3.9",
    zip_safe=False,
)
