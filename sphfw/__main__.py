"""``python -m sphfw`` is the ``sphfw`` command."""
from .cli import main

main()
