# A CI job (GitHub Actions syntax) for a project that commits symgen's output: the generated
# code must be what the tables give, and a pull request that changes a table gets a comment
# saying which models changed.
name: symgen
on: [pull_request]
jobs:
  models:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
        with: {fetch-depth: 0}
      - uses: actions/setup-python@v5
        with: {python-version: "3.11"}
      - run: pip install symgen
      - name: generated code is up to date
        run: symgen build --check -q robots/*.yaml
      - name: what the table changes did to the models
        run: |
          for t in $(git diff --name-only origin/main -- robots/); do
            symgen diff --git origin/main "$t" --format markdown >> diff.md || true
          done
