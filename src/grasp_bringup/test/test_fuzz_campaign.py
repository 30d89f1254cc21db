"""The fuzz campaign's hang verdict: a node that stays silent is hung, one that beats again
within the grace (the whole machine stalled, the observer with it) is not."""

import threading
import time

from grasp_bringup.fuzz_campaign import Campaign
from grasp_common.heartbeat import HealthBook


class Graph:
    def get_node_names_and_namespaces(self):
        return [('sim', '/'), ('grasp_executor', '/')]


def campaign_with_beats_long_ago():
    campaign = object.__new__(Campaign)  # no rclpy node: only the verdict is under test
    campaign.node = Graph()
    campaign._health = HealthBook(0.2)
    long_ago = time.monotonic() - 1.0
    for node in ('/sim', '/grasp_executor'):
        campaign._health.record(node, [], [], long_ago)
    return campaign


def test_a_node_that_stays_silent_is_reported_after_the_grace():
    campaign = campaign_with_beats_long_ago()
    found = campaign.silent_nodes(grace=0.3)
    assert [node for node, _ in found] == ['/grasp_executor', '/sim']
    assert all('no heartbeat' in what for _, what in found)


def test_a_node_that_beats_again_within_the_grace_is_not_hung():
    campaign = campaign_with_beats_long_ago()

    def sim_recovers():
        time.sleep(0.05)
        campaign._health.record('/sim', [], [], time.monotonic())

    thread = threading.Thread(target=sim_recovers)
    thread.start()
    found = campaign.silent_nodes(grace=2.0)
    thread.join()
    assert [node for node, _ in found] == ['/grasp_executor']


def test_a_node_off_the_graph_is_not_reported():
    campaign = campaign_with_beats_long_ago()
    campaign._health.record('/gone', [], [], time.monotonic() - 1.0)
    assert '/gone' not in {node for node, _ in campaign.silent_nodes(grace=0.0)}
