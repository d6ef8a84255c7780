from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['launch_scripts', 'launch_scripts.experiments', 'launch_scripts.nodes', 'launch_scripts.tools'],
    package_dir={'': 'src'}))
