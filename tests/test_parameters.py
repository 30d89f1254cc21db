"""One home per parameter: docs/parameters.md is generated from the nodes' tables, and the
default cell's YAML files only override declared parameters, each with its reason."""

import os

import pytest

from grasp_bringup import parameter_docs

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.fixture(autouse=True)
def _root(monkeypatch):
    monkeypatch.setattr(parameter_docs, 'ROOT', ROOT)


def test_parameters_page_is_generated_from_the_tables():
    with open(os.path.join(ROOT, 'docs', 'parameters.md')) as f:
        committed = f.read()
    assert committed == parameter_docs.render(), (
        'docs/parameters.md is out of date: run ./cell params and commit it'
    )


def test_yaml_files_only_override_declared_parameters_with_a_reason():
    assert parameter_docs.problems() == []


def test_every_node_of_the_cell_has_a_table():
    found = parameter_docs.nodes()
    assert len(found) == 11
    for spec, table, _ in found:
        names = [p.name for p in table]
        assert names, spec.name
        assert len(names) == len(set(names)), f'{spec.name} declares a name twice'


def test_problems_name_what_is_wrong(tmp_path, monkeypatch):
    bad = tmp_path / 'bad.yaml'
    bad.write_text(
        '/**:\n  ros__parameters:\n    d_min: 0.015   # same as the default\n'
        '    d_max: -1.0\n    no_such: 3   # unknown\n'
    )
    original = parameter_docs.nodes

    def nodes(cell=parameter_docs.DEFAULT_CELL):
        out = []
        for spec, table, _files in original(cell):
            if spec.name == 'object_similarity':
                import yaml

                from grasp_common.parameters import flatten

                out.append(
                    (
                        spec,
                        table,
                        [(str(bad), flatten(yaml.safe_load(bad.read_text()), spec.name))],
                    )
                )
        return out

    monkeypatch.setattr(parameter_docs, 'nodes', nodes)
    problems = '\n'.join(parameter_docs.problems())
    assert 'd_min restates the default' in problems
    assert 'd_max: -1.0 is outside [0, ∞]' in problems
    assert 'd_max overrides the default without a comment why' in problems
    assert 'no_such is not a parameter of object_similarity' in problems
