#!/usr/bin/python3
"""Writes the measured-style burr profiles of profiles/ (see profiles/README.md):
CSV of x2,h pairs in metres with a header line, x2 increasing. Deterministic:
running it again writes the same files.
"""
import os
import random

OUT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "profiles")
MM = 1e-3


def write(name, points):
    with open(os.path.join(OUT, name + ".csv"), "w") as f:
        f.write("x2,h\n")
        for x2, h in points:
            f.write(f"{x2 * MM:.6g},{h * MM:.6g}\n")


def step():
    """A sharp step: 1.6 mm of burr rising within 0.1 mm at 15 mm, falling at 35 mm."""
    return [(0, 0), (15, 0), (15.1, 1.6), (34.9, 1.6), (35, 0), (50, 0)]


def sawtooth():
    """Seven teeth, 5 mm apart from 8 mm: each rises 1.4 mm over 4.5 mm and drops in 0.5 mm."""
    points = [(0, 0)]
    for tooth in range(7):
        start = 8 + 5 * tooth
        points += [(start, 0), (start + 4.5, 1.4)]
    points += [(43, 0), (50, 0)]
    return points


def rough():
    """A rough random burr: 1.2 mm on average, a new height every 0.4 mm drawn
    from [0.6, 1.8] mm, with 2 mm ramps at both ends (5-7 mm and 43-45 mm)."""
    draw = random.Random(20261215)
    points = [(0, 0), (5, 0)]
    x2 = 7.0
    while x2 <= 43.0 + 1e-9:
        points.append((round(x2, 1), 0.6 + 1.2 * draw.random()))
        x2 += 0.4
    points += [(45, 0), (50, 0)]
    return points


def main():
    os.makedirs(OUT, exist_ok=True)
    for name, make in (("step", step), ("sawtooth", sawtooth), ("rough", rough)):
        write(name, make())
    print(f"make_profiles: wrote step, sawtooth and rough to {OUT}")


if __name__ == "__main__":
    main()
