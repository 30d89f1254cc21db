"""Keep freed memory for the next allocation of its size, instead of fresh pages. No rclpy.

glibc's malloc serves a block above its mmap threshold (128 kB at start, raised up to
32 MB as such blocks are freed) from pages of its own and gives them back on free, and it
hands the top of its heap back to the kernel once more than its trim threshold is free
there. The next block of that size then comes on fresh pages, and each fresh page costs a
page fault when it is first touched: about 4 µs on this cell's virtual machines, so an
image-sized array (640x480 float64: 2.4 MB, 600 pages) costs about 2.5 ms before anything
is computed in it (docs/results/profile/README.md, "Page faults"). The nodes make such
arrays for every image they render, publish, take or analyse.

:func:`keep_freed_memory` raises both thresholds once per process: blocks up to 32 MB (the
largest glibc allows as a threshold) come from the heap, and freed memory stays there for
the next one. A process keeps its peak heap: tens of MB for a node.
"""

import ctypes
import ctypes.util
import os
import resource

M_TRIM_THRESHOLD = -1  # glibc's mallopt parameters (malloc.h)
M_MMAP_THRESHOLD = -3
MMAP_THRESHOLD_MAX = 32 * 2**20  # B: glibc's upper limit on 64-bit machines
TRIM_THRESHOLD = 128 * 2**20  # B of free heap top kept


# the same for processes about to start (glibc reads these at start)
ENVIRONMENT = {
    'MALLOC_MMAP_THRESHOLD_': str(MMAP_THRESHOLD_MAX),
    'MALLOC_TRIM_THRESHOLD_': str(TRIM_THRESHOLD),
}
SWITCH = 'CELL_MALLOC'  # 'default': leave malloc as it is (to measure against)


def keep_freed_memory(mmap_threshold=MMAP_THRESHOLD_MAX, trim_threshold=TRIM_THRESHOLD):
    """Set glibc's mmap and trim thresholds (bytes) for this process; False where the C
    library has no ``mallopt`` (not glibc) or refuses a value, or where the environment
    says ``CELL_MALLOC=default``."""
    if os.environ.get(SWITCH) == 'default':
        return False
    name = ctypes.util.find_library('c')
    if name is None:
        return False
    mallopt = getattr(ctypes.CDLL(name), 'mallopt', None)
    if mallopt is None:
        return False
    mallopt.argtypes, mallopt.restype = (ctypes.c_int, ctypes.c_int), ctypes.c_int
    return bool(mallopt(M_MMAP_THRESHOLD, int(mmap_threshold))) and bool(
        mallopt(M_TRIM_THRESHOLD, int(trim_threshold))
    )


def environment():
    """:data:`ENVIRONMENT` for a child process, or nothing with ``CELL_MALLOC=default`` (a
    value the environment has already is kept)."""
    if os.environ.get(SWITCH) == 'default':
        return {}
    return {k: v for k, v in ENVIRONMENT.items() if k not in os.environ}


def minor_faults():
    """This process's minor page faults so far (pages the kernel had to hand it)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt
