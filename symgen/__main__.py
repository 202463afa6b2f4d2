"""``python -m symgen``: the command line, as the ``symgen`` script."""

from .cli import main

if __name__ == "__main__":  # pragma: no cover
    main(prog_name="symgen")
