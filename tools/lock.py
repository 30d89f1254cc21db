"""Resolve requirements.txt into requirements.lock: every distribution, pinned exactly.

pip freeze cannot be used: the ros-jazzy wheels also drop egg-info metadata of their
generated Python packages (action_msgs, ...) into site-packages, which freeze lists
but no index serves. pip's resolver report names only real distributions.
Usage: python lock.py REQUIREMENTS_TXT LOCK_FILE
"""

import json
import subprocess
import sys
import tempfile
from pathlib import Path


def main(requirements, lock):
    with tempfile.NamedTemporaryFile(suffix='.json') as report:
        subprocess.run(
            [
                sys.executable,
                '-m',
                'pip',
                'install',
                '--quiet',
                '--dry-run',
                '--ignore-installed',
                '--report',
                report.name,
                '-r',
                requirements,
            ],
            check=True,
        )
        resolved = json.loads(Path(report.name).read_text())['install']
    pins = sorted(
        {(item['metadata']['name'].lower(), item['metadata']['version']) for item in resolved}
    )
    with open(lock, 'w') as out:
        out.write(
            '# The full pinned closure of requirements.txt on Python 3.11 (made by ./cell lock).\n'
        )
        for name, version in pins:
            out.write(f'{name}=={version}\n')
    print(f'lock: {len(pins)} distributions pinned in {lock}', file=sys.stderr)


if __name__ == '__main__':
    if len(sys.argv) != 3:
        sys.exit('usage: lock.py REQUIREMENTS_TXT LOCK_FILE')
    main(*sys.argv[1:])
