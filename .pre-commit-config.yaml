# pre-commit hooks: `pip install pre-commit && pre-commit install` once; then each commit runs these.
# They call the tools pinned in environment.txt (language: system), so the hooks check what CI checks.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: ruff check --force-exclude
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format
        entry: ruff format --force-exclude --check
        language: system
        types: [python]
      - id: notebooks
        name: notebooks match their percent-format sources
        entry: python tools/make_notebooks.py --check
        language: system
        pass_filenames: false
        files: ^notebooks/
      - id: import-layers
        name: import layers (import-linter)
        entry: lint-imports
        language: system
        pass_filenames: false
        types: [python]
        files: ^tgvkit/
