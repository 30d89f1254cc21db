"""Beats and HealthBook: which thread stopped, which node stopped answering, bad beats."""

import math

import pytest

from grasp_common.heartbeat import Beats, HealthBook


class FakeClock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def test_beats_report_how_long_each_thread_has_been_silent():
    clock = FakeClock()
    beats = Beats(clock)
    beats.beat('executor')
    beats.beat('loop')
    clock.now += 2.5
    beats.beat('executor')
    assert beats.silent() == {'executor': 0.0, 'loop': 2.5}
    beats.clear()
    assert beats.silent() == {}


def test_a_node_whose_beats_stop_is_unresponsive_after_the_timeout():
    book = HealthBook(timeout=5.0)
    assert book.record('/sim', ['executor', 'loop'], [0.0, 0.01], now=0.0) == ''
    assert book.unresponsive(now=4.9) == []
    [(node, what)] = book.unresponsive(now=5.5)
    assert node == '/sim' and 'no heartbeat for 5.5 s' in what


def test_a_thread_that_stopped_running_names_the_thread():
    book = HealthBook(timeout=5.0)
    book.record('/sim', ['executor', 'loop'], [0.0, 4.0], now=10.0)
    assert book.unresponsive(now=10.5) == []
    # the beat itself is fresh, but it says the loop has not run for 6 s by now
    [(node, what)] = book.unresponsive(now=12.0)
    assert node == '/sim' and what == 'its loop thread has not run for 6.0 s'
    book.record('/sim', ['executor', 'loop'], [0.0, 0.0], now=12.1)  # it came back
    assert book.unresponsive(now=12.2) == []


def test_a_stopped_node_is_named_for_its_missing_beats_not_its_loop():
    # its last beat gave the loop an age of 0.6 s (a loaded machine): by extrapolation the
    # loop passes the timeout before the beats do, but the whole process stopped
    book = HealthBook(timeout=3.0)
    book.record('/sim', ['executor', 'loop'], [0.0, 0.6], now=10.0)
    assert book.unresponsive(now=12.7) == []
    [(node, what)] = book.unresponsive(now=13.1)
    assert node == '/sim' and what.startswith('no heartbeat for 3.1 s')


def test_a_thread_silent_at_the_last_beat_is_named_after_the_beats_stop():
    book = HealthBook(timeout=3.0)
    book.record('/sim', ['executor', 'loop'], [0.0, 3.5], now=10.0)  # the loop: stuck
    [(node, what)] = book.unresponsive(now=11.8)  # the node silent too, for 1.8 s
    assert node == '/sim' and what == 'its loop thread has not run for 5.3 s'


def test_one_beat_claiming_a_long_silence_does_not_outweigh_fresh_ones():
    book = HealthBook(timeout=5.0)
    book.record('/sim', ['executor', 'loop'], [0.0, 0.0], now=10.0)
    book.record('/sim', ['executor', 'loop'], [0.0, 1e300], now=10.1)  # stale or forged
    assert book.unresponsive(now=10.2) == []


def test_a_node_that_leaves_the_graph_beating_is_forgotten_one_that_hung_is_not():
    book = HealthBook(timeout=4.0)
    book.record('/ended', ['executor'], [0.0], now=10.0)
    book.record('/hung', ['executor'], [0.0], now=7.0)
    assert book.forget_if_left('/ended', now=11.0)  # gone 1 s after its last beat
    assert not book.forget_if_left('/hung', now=11.0)  # silent 4 s before it went
    assert [n for n, _ in book.unresponsive(now=11.5)] == ['/hung']


def test_forgotten_nodes_are_not_reported():
    book = HealthBook(timeout=1.0)
    book.record('/a', ['executor'], [0.0], now=0.0)
    book.record('/b', ['executor'], [0.0], now=0.0)
    assert book.forget_if_left('/a', now=0.2)
    assert book.nodes() == ['/b']
    assert [n for n, _ in book.unresponsive(now=3.0)] == ['/b']


@pytest.mark.parametrize(
    ('node', 'threads', 'silent'),
    [
        ('', ['executor'], [0.0]),
        ('/x', ['executor', 'loop'], [0.0]),
        ('/x', ['executor'], [math.nan]),
        ('/x', ['executor'], [-1.0]),
        ('/x', ['executor'], [math.inf]),
    ],
)
def test_malformed_beats_are_refused_with_a_reason_and_change_nothing(node, threads, silent):
    book = HealthBook(timeout=1.0)
    assert book.record(node, threads, silent, now=0.0) != ''
    assert book.nodes() == []


@pytest.mark.parametrize('timeout', [0.0, -1.0, math.nan, math.inf])
def test_the_timeout_must_be_positive_and_finite(timeout):
    with pytest.raises(ValueError):
        HealthBook(timeout)
