"""How closely the closed-loop controller follows a plan on the bicycle model (no town, a second):

    python scripts/controller_tracking.py

The reference of `uad.closed_loop.tracking` (4 -> 9 m/s, a 15 m left arc, replanned at 2 Hz,
controlled at 10 Hz), driven once as is and once with a stop: the largest distance to its path and
to where it is at each time, and the distance and speed at the end. docs/closed_loop.md quotes this
table; tests/test_closed_loop.py bounds the same numbers.
"""

from __future__ import annotations

import argparse

from uad.closed_loop.tracking import DURATION, track_reference


def main(argv=None) -> None:
    argparse.ArgumentParser(description=__doc__.split("\n")[0]).parse_args(argv)
    print(
        f"## Controller tracking a time-parametrised reference ({DURATION:g} s, default vehicle and controller)\n"
    )
    print(
        "| reference | max off its path (m) | max off its position (m) | off its position at the end (m) | final speed (m/s) |"
    )
    print("|---|---:|---:|---:|---:|")
    for stop, label in ((False, "speed-up and left arc"), (True, "same, then a stop")):
        r = track_reference(stop)
        print(
            f"| {label} | {r['cross_track']:.2f} | {r['position']:.2f} | {r['final_position']:.2f} | "
            f"{r['final_speed']:.2f} |"
        )


if __name__ == "__main__":
    main()
