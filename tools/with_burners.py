"""Run a command while N processes keep every core they get busy: the cell's correctness
must not depend on the machine being fast (its reactions live in sim time).

Usage: python3 tools/with_burners.py N CMD [ARGS...]   (exit code: CMD's)
"""

import multiprocessing
import subprocess
import sys


def burn():
    x = 0
    while True:
        x = (x * 1103515245 + 12345) % 2147483648


def main(argv):
    if len(argv) < 2 or not argv[0].isdigit():
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    burners = [multiprocessing.Process(target=burn, daemon=True) for _ in range(int(argv[0]))]
    for burner in burners:
        burner.start()
    print(f'with_burners: {len(burners)} CPU burners running', file=sys.stderr, flush=True)
    try:
        return subprocess.call(argv[1:])
    finally:
        for burner in burners:
            burner.terminate()


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
