"""The cell's SROS2 policy through upstream sros2, where sros2 is not installed (the pip
path): validated against sros2's policy schema, turned into DDS permissions by its
stylesheet (validated against the DDS schema), and made into a keystore by its
generate_artifacts. Prints which enclaves' permissions let them command the arm, the
gripper and the executor.

Needs sros2's sources (SROS2: the package directory holding sros2/ and xml_cache/), lxml
and cryptography 41 (sros2 0.13 passes the curve class, which later versions refuse), and
ament_index_python finding a package 'sros2' whose share directory holds xml_cache/
(importing sros2 points libxml2's catalog there, so that the schemas' xml.xsd needs no
network). Command and figures: README.md beside this file.

    python check_with_sros2.py SROS2 POLICY KEYSTORE
"""

import pathlib
import re
import sys

from lxml import etree

GUARDED = (
    'rt/arm_controller/joint_trajectory',
    'rq/arm_controller/follow_joint_trajectory/_action/send_goalRequest',
    'rq/gripper_controller/gripper_cmd/_action/send_goalRequest',
    'rq/execute_grasp/_action/send_goalRequest',
)


def main(source, policy_path, keystore):
    sys.path.insert(0, source)
    import sros2  # noqa: F401  (sets XML_CATALOG_FILES before lxml reads a schema)
    from sros2.api._artifact_generation import generate_artifacts

    base = pathlib.Path(source) / 'sros2' / 'policy'
    policy = etree.parse(policy_path)
    policy.xinclude()
    etree.XMLSchema(etree.parse(str(base / 'schemas' / 'policy.xsd'))).assertValid(policy)
    print('policy valid against sros2 policy.xsd')
    transform = etree.XSLT(etree.parse(str(base / 'templates' / 'dds' / 'permissions.xsl')))
    dds = transform(policy, allow_ros_discovery_topic=etree.XSLT.strparam('1'))
    schema = etree.XMLSchema(etree.parse(str(base / 'schemas' / 'dds' / 'permissions.xsd')))
    schema.assertValid(dds)
    grants = dds.findall('.//grant')
    print(f'DDS permissions valid against permissions.xsd: {len(grants)} grants')
    for grant in grants:
        published = {t.text for t in grant.findall('.//allow_rule/publish/topics/topic')}
        # in any namespace (a fleet's /cell_K)
        mine = sorted(
            t for t in published for g in GUARDED if re.fullmatch(r'(rt|rq)(/\w+)*/' + g[3:], t)
        )
        if mine:
            print(f'  {grant.get("name")} may publish {", ".join(mine)}')
    generate_artifacts(
        keystore_path=pathlib.Path(keystore),
        identity_names=[],
        policy_files=[pathlib.Path(policy_path)],
    )
    root = pathlib.Path(keystore) / 'enclaves'
    enclaves = sorted('/' + str(p.parent.relative_to(root)) for p in root.glob('**/cert.pem'))
    print(f'keystore {keystore}: {len(enclaves)} enclaves with certificates: {enclaves}')


if __name__ == '__main__':
    main(*sys.argv[1:4])
