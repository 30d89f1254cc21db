"""StampMatcher: the messages of one image are handed on together, in stamp order."""

from types import SimpleNamespace

from grasp_vision.image_messages import StampMatcher


def msg(sec, nanosec=0):
    return SimpleNamespace(header=SimpleNamespace(stamp=SimpleNamespace(sec=sec, nanosec=nanosec)))


def test_complete_sets_are_handed_on_and_older_ones_dropped():
    done, dropped = [], []
    m = StampMatcher({'rgb', 'info'}, done.append, lambda s, missing: dropped.append((s, missing)))
    m.add(msg(1), 'rgb')  # never completes: its info is lost
    m.add(msg(2), 'info')
    assert done == []
    m.add(msg(2), 'rgb')
    assert [sorted(e) for e in done] == [['info', 'rgb']]
    assert dropped == [((1, 0), ['info'])]
    assert m.pending == {}


def test_incomplete_sets_are_bounded():
    m = StampMatcher({'rgb', 'pose'}, lambda e: None, keep=5)
    for sec in range(100):
        m.add(msg(sec), 'rgb')  # the poses never come
    assert len(m.pending) == 5 and min(m.pending) == (95, 0)
