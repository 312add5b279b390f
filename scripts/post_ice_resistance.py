#!/usr/bin/python3
"""Ice resistance of a ship-in-ice run: reads DEM/post/resistance.txt and reports the
mean and maximum ice resistance over the window from the whole bow in the ice to the
stem one characteristic length from the far edge, beside Lindqvist's formula and the
paper's values; how far the damage spread; the crack sequence. Writes
post/resistance.png, post/ice_snapshots.png and post/summary.json
(scripts/icefoam/ice_resistance.py). The run's inputs come from its own record,
post/run.json.

Usage: post_ice_resistance.py CASE/DEM"""
import argparse

from icefoam import ice_resistance


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dem")
    args = parser.parse_args()
    ice_resistance.post_process(args.dem)


if __name__ == "__main__":
    main()
