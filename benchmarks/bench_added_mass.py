"""Cable added mass cost: one right-hand side of bench_core's towed cable (point body, 10 to 1000 links)
with the cable's added mass (Can = 1, 3x3 node masses) against the same cable without it (Can = 0,
the scalar-mass path).

Run: python benchmarks/bench_added_mass.py   (prints a table; nothing here is a unit test)

Issue 14 asks that taut runs without added mass cost what they cost before (they take the unchanged
scalar path) and that the added mass keep the solve O(N). Measured on a shared 2-core machine under
load (load average 5-7: +-25 % between rounds), best of rounds, us per right-hand side:
100 links: base commit 54.9, Can = 0 25.4 to 51.5, Can = 1 68.9; 1000 links: base 392, Can = 0 432,
Can = 1 399 to 544 (this script's ratio Can=1 / Can=0: 1.65 at 10 and 100 links, 1.12 at 1000).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from bench_core import rhs_seconds, towed_system


def with_added_mass(n_links: int, can: float):
    """bench_core's towed system with the cable's normal added mass ``can``."""
    system = towed_system(n_links)
    types = [dataclasses.replace(ct, normal_added_mass=can) for ct in system.cable_types]
    return dataclasses.replace(system, cable_types=types)


def main() -> None:
    sizes = [10, 100, 1000]
    print("right-hand side cost, towed cable, compiled loop (best of 5)")
    print(f"{'links':>6} {'Can=0 us':>10} {'Can=1 us':>10} {'ratio':>7}")
    for n in sizes:
        d = np.tile([-np.cos(0.5), 0.0, np.sin(0.5)], (n, 1))
        off = rhs_seconds(with_added_mass(n, 0.0), d)[0]
        on = rhs_seconds(with_added_mass(n, 1.0), d)[0]
        print(f"{n:6d} {off * 1e6:10.2f} {on * 1e6:10.2f} {on / off:7.3f}")


if __name__ == "__main__":
    main()
