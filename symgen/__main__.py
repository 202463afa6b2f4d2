"""``python -m symgen``: the command line, as the ``symgen`` script."""

from .cli import run

if __name__ == "__main__":  # pragma: no cover
    run()
