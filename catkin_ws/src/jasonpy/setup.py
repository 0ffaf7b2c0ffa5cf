"""Two ways in: catkin (catkin_python_setup, catkin_make install) reads the layout from here;
`pip install catkin_ws/src/jasonpy` reads pyproject.toml, with no catkin_pkg in its build env."""
from setuptools import setup

try:
    from catkin_pkg.python_setup import generate_distutils_setup
except ImportError:
    setup()
else:
    setup(**generate_distutils_setup(
        packages=["jasonpy", "jasonpy.syntax", "jasonpy.semantics", "jasonpy.stdlib"],
        package_dir={"": "src"},
        package_data={"jasonpy.stdlib": ["*.asl"]}))
