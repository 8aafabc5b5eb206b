"""``python -m decktow.validation.analytic [--fast]``: print the analytic set's markdown section."""

from .document import main

main()
