"""``python -m proofs``: run the lemma proofs (see :mod:`proofs.runner`)."""
import sys

from proofs.runner import main

__all__ = []

if __name__ == "__main__":
    sys.exit(main())
