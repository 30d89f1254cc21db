# Checks before a commit: `pre-commit install` once (pre-commit is not a dependency of the
# cell; any pre-commit >= 3 runs these). The hooks call the ruff that ./cell setup pinned in
# .venv (requirements.lock), so the check is the one tests/test_style.py and CI run, and
# it needs no network.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check (ruff.toml)
        entry: .venv/bin/ruff check --force-exclude
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format --check (ruff.toml)
        entry: .venv/bin/ruff format --check --force-exclude
        language: system
        types: [python]
