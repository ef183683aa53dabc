"""``python -m sphfw`` is the ``sphfw`` command (both start here)."""
from __future__ import annotations

import sys


def main() -> None:
    """The command line, with a Ctrl-C while it is still importing (click, then sphfw's modules
    as a command needs them) reported as one line and exit code 130 instead of a traceback."""
    try:
        from .cli import main as cli
    except KeyboardInterrupt:
        print("sphfw: interrupted", file=sys.stderr)
        sys.exit(130)
    cli()


if __name__ == "__main__":
    main()
