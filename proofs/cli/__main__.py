"""``python -m proofs.cli``: the navproof command."""

import sys

from proofs.cli import main

sys.exit(main())
