# The same checks as CI (.ci/run), run with the project's own environment:
#   pip install -e ".[test]" pre-commit && pre-commit install
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: ruff check
        language: system
        types: [python]
      - id: mypy
        name: mypy hypoid_exu
        entry: mypy hypoid_exu
        language: system
        pass_filenames: false
        types: [python]
