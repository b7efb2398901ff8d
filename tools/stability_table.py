"""The Manchester Wagon's linear critical speed with conical wheels of conicity 0.05, 0.15 and 0.3
on UIC60 at 1/40 (docs/theory.md's table), and its figure (docs/figures/manchester_stability.png)
of the least damped lateral mode's damping ratio against speed: the wheelsets' and bogies'
lateral, yaw and kinematic modes and the car body's sway, the ones that hunt (the least damped
mode of all is the bogies' longitudinal mode on their traction links, 1.1 Hz and 0.01-0.5 % of
critical at every speed, which would hide them). Run `python tools/stability_table.py [--out FIGURE]`
from the repository.

Conical wheels (radius falling linearly outwards, no flange) have the same equivalent conicity at
every amplitude, so the linearisation's conicity is the one named.
"""

from __future__ import annotations

import argparse
import dataclasses

import raildyn
from raildyn.profiles import conical_wheel


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="manchester_stability.png", help="figure file")
    parser.add_argument("--speeds", default="10:150:2", help="start:stop:step [m/s]")
    args = parser.parse_args()
    from raildyn.analyses.stability import speed_range
    from raildyn.plotting import _new_figure, save_figure

    speeds = speed_range(args.speeds)
    wagon = raildyn.load_scenario("scenarios/manchester_s_curve.yaml")
    figure, axes = _new_figure(1, (8.0, 4.5))
    print(f"{'conicity':>9} {'critical speed [m/s]':>21} {'[km/h]':>8}  mode")
    for conicity in (0.05, 0.15, 0.3):
        result = raildyn.stability(dataclasses.replace(wagon, pair=wagon.pair.with_wheel(conical_wheel(conicity))), speeds)
        critical = result.critical_speed
        print(f"{conicity:9.2f} {critical if critical is not None else float('nan'):21.2f} "
              f"{3.6 * critical if critical is not None else float('nan'):8.1f}  {result.critical_mode}", flush=True)
        axes[0].plot([s.speed for s in result.sweep], [s.least_damped_lateral.damping_ratio for s in result.sweep],
                     label=f"conicity {conicity:g}")
        if critical is not None:
            axes[0].axvline(critical, color=axes[0].get_lines()[-1].get_color(), ls="--", lw=0.8)
    axes[0].axhline(0.0, color="k", lw=0.8)
    axes[0].set_ylim(-0.1, 0.3)
    axes[0].set_xlabel("speed [m/s]")
    axes[0].set_ylabel("least damped lateral mode: damping ratio [-]")
    axes[0].set_title("Manchester Wagon, conical wheels on UIC60 1/40: linear stability")
    axes[0].legend()
    axes[0].grid(True, alpha=0.3)
    save_figure(figure, args.out, overwrite=True)
    print(f"figure written to {args.out}")


if __name__ == "__main__":
    main()
