"""Point the ros-jazzy wheels' CMake exports at this venv's Python and numpy headers.

The wheels were built in a manylinux container, so their exported CMake targets name
/opt/python/cp311-cp311/... for the Python and numpy include directories; building an
interface package against them fails until those paths are this machine's.
Usage: python fix_cmake_paths.py VENV
"""

import pathlib
import sys
import sysconfig

import numpy

BUILD_PREFIX = '/opt/python/cp311-cp311'


def main(venv):
    replacements = {
        BUILD_PREFIX + '/include/python3.11': sysconfig.get_paths()['include'],
        BUILD_PREFIX + '/lib/python3.11/site-packages/numpy/_core/include': numpy.get_include(),
    }
    changed = 0
    leftover = []
    for path in pathlib.Path(venv, 'share').rglob('*.cmake'):
        text = path.read_text()
        if BUILD_PREFIX not in text:
            continue
        new = text
        for old, repl in replacements.items():
            new = new.replace(old, repl)
        if new != text:
            path.write_text(new)
            changed += 1
        if BUILD_PREFIX in new:
            leftover.append(str(path))
    print(f'fix_cmake_paths: rewrote {changed} CMake files', file=sys.stderr)
    for path in leftover:
        print(f'fix_cmake_paths: warning: {path} still names {BUILD_PREFIX}', file=sys.stderr)


if __name__ == '__main__':
    if len(sys.argv) != 2:
        sys.exit('usage: fix_cmake_paths.py VENV')
    main(sys.argv[1])
