"""A watchdog that needs no GIL: after a delay a C library thread calls ``_exit(code)``.

A Python ``threading.Timer`` cannot fire while the main thread holds the GIL inside a C
call that does not return, and that is how an ending node hung here: rclpy's
``destroy_node`` keeps the GIL through ``rcl_node_fini``, and Fast DDS's clean-up of it
waited forever on a loaded machine (tests/test_shutdown.py, the Python watchdog's thread
still waiting 30 s later). POSIX ``timer_create`` with ``SIGEV_THREAD`` has glibc start a
thread that calls the notify function with the timer's value: here ``_exit`` itself, with
the exit code as that value. Linux with glibc only; ``arm`` returns None elsewhere.
"""

import ctypes

SIGEV_THREAD = 2  # <signal.h>
CLOCK_MONOTONIC = 1  # <time.h>


class _Sigval(ctypes.Union):
    _fields_ = [('sival_int', ctypes.c_int), ('sival_ptr', ctypes.c_void_p)]


class _NotifyThread(ctypes.Structure):
    _fields_ = [('function', ctypes.c_void_p), ('attribute', ctypes.c_void_p)]


class _SigeventUnion(ctypes.Union):
    _fields_ = [('pad', ctypes.c_int * 12), ('tid', ctypes.c_int), ('thread', _NotifyThread)]


class _Sigevent(ctypes.Structure):  # struct sigevent: 64 bytes on Linux
    _fields_ = [
        ('value', _Sigval),
        ('signo', ctypes.c_int),
        ('notify', ctypes.c_int),
        ('un', _SigeventUnion),
    ]


class _Timespec(ctypes.Structure):
    _fields_ = [('sec', ctypes.c_long), ('nsec', ctypes.c_long)]


class _Itimerspec(ctypes.Structure):
    _fields_ = [('interval', _Timespec), ('value', _Timespec)]


class Watchdog:
    def __init__(self, libc, timer):
        self._libc, self._timer = libc, timer

    def cancel(self):
        if self._timer is not None:
            self._libc.timer_delete(self._timer)
            self._timer = None


def arm(seconds, code):
    """End the process with ``code`` after ``seconds`` of steady time unless cancelled;
    returns the Watchdog, or None where the C library offers no such timer."""
    if not seconds > 0:
        raise ValueError('the watchdog needs a delay above 0 s')
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        create, settime, delete = libc.timer_create, libc.timer_settime, libc.timer_delete
        exit_now = libc._exit
    except (OSError, AttributeError):
        return None
    create.argtypes = [ctypes.c_int, ctypes.POINTER(_Sigevent), ctypes.POINTER(ctypes.c_void_p)]
    spec_p = ctypes.POINTER(_Itimerspec)
    settime.argtypes = [ctypes.c_void_p, ctypes.c_int, spec_p, ctypes.c_void_p]
    delete.argtypes = [ctypes.c_void_p]
    event = _Sigevent()
    event.notify = SIGEV_THREAD
    event.value.sival_int = int(code)
    event.un.thread.function = ctypes.cast(exit_now, ctypes.c_void_p).value
    timer = ctypes.c_void_p()
    if create(CLOCK_MONOTONIC, ctypes.byref(event), ctypes.byref(timer)) != 0:
        return None
    spec = _Itimerspec()
    spec.value.sec = int(seconds)
    spec.value.nsec = min(int(round((seconds - int(seconds)) * 1e9)), 999_999_999)
    if settime(timer, 0, ctypes.byref(spec), None) != 0:
        delete(timer)
        return None
    return Watchdog(libc, timer)
