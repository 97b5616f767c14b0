"""``python -m crashrecon.cli``: the console entry point, from the package (its ``app``)."""

from crashrecon.cli import main

main()
