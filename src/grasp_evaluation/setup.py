from setuptools import setup

setup()  # declared in setup.cfg
