"""The operator of tests/test_two_hosts.py: on the knowledge host, wait for a cell across
the link, present one object to it (spawn, one learn_grasp goal, remove) and print the
report's row as JSON. Usage: python two_hosts_driver.py NAMESPACE OBJECT STEPS"""

import argparse
import json
import os
import sys

import rclpy

from grasp_bringup import learn_job
from grasp_common import node_main


def main(namespace, name, steps):
    rclpy.init()
    node = rclpy.create_node('two_hosts_driver')
    try:
        status = learn_job.wait_for_cell(node, 120.0, namespace)
        if status is None or status.missing:
            missing = ', '.join(status.missing) if status else 'no status'
            print(json.dumps({'error': f'the cell did not come up: {missing}'}))
            return 1
        job = argparse.Namespace(steps=steps, strategy='zhang', use_learned=False, timeout=120.0)
        (row,) = learn_job.present(
            node, namespace, [(1, name)], job, os.environ['CELL_STORE'], {}, lambda _: None
        )
        print(json.dumps({k: v for k, v in row.items() if not k.endswith('penalties')}))
        return 0
    finally:
        node_main.destroy_node(node)  # its action client first (see node_main.destroy_node)
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main(sys.argv[1], sys.argv[2], int(sys.argv[3])))
