"""sympy's cache size, set before sympy is first imported (``symgen/__init__`` imports this
module first).

sympy memoizes its arithmetic (``cacheit``: Mul and Add construction, assumptions,
``as_ordered_terms``, ...) in caches of ``SYMPY_CACHE_SIZE`` entries, 1000 by default, a
value it reads once, when it is imported. A model's build meets the same products again
and again: the rotations of every projection frame a Jacobian tries, the Newton-Euler
recursion of every dynamic model, the canonical order of each sum in every printer. With
100 000 entries, measured on this project's 2-core machine: the RX-90's models in one
process 4.5 s -> 3.3 s, the whole build of the 24-joint chain 49 s -> 34 s, for 90 MB more
memory (242 MB at n = 24). The output does not depend on it. A value the user set wins; a
sympy imported before symgen keeps the size it was imported with.
"""

from __future__ import annotations

import os

os.environ.setdefault("SYMPY_CACHE_SIZE", "100000")
