"""NN contact backend speed: one online call, batched per configuration over 1e5 configurations
(with DIFF beside it), the parts of a batched call, and (--train) the training time of one laying
angle. Run `python benchmarks/bench_nn.py [--laying-angle 0.05] [--train]`.

Targets (issue 6): one online call <= 20 us, <= 0.5 us per configuration batched over 1e5;
full training of one laying angle <= 15 min on one core.
"""

from __future__ import annotations

import argparse
import time

from bench_contact_mechanics import best_time  # noqa: E402  (this folder is on sys.path)
from raildyn.contact import WheelRailPair, backend_for
from raildyn.contact.metrics import table_9_sample


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--laying-angle", type=float, default=1 / 40)
    parser.add_argument("--train", action="store_true", help="also time a full training (minutes)")
    args = parser.parse_args()
    pair = WheelRailPair(laying_angle=args.laying_angle)
    print(f"{pair!r}")
    nn, diff = backend_for("NN", pair), backend_for("DIFF", pair)
    gy, yaw, roll = table_9_sample(100_000, seed=1)
    batched = best_time(lambda: nn.find(gy, yaw, roll), 3) / gy.size
    print(f"NN batched over {gy.size} configurations: {batched * 1e6:8.3f} us/configuration")
    n = 10_000
    diff_batched = best_time(lambda: diff.find(gy[:n], yaw[:n], roll[:n]), 1) / n
    print(f"DIFF batched over {n} configurations: {diff_batched * 1e6:8.1f} us/configuration "
          f"(NN {diff_batched / batched:.0f} x faster)")
    single = best_time(lambda: [nn.find(gy[i], yaw[i], roll[i]) for i in range(200)], 5) / 200
    print(f"NN one online call (find of one configuration): {single * 1e6:8.1f} us")
    # the parts of a batched call
    config_yaw, config_roll, config_gy = yaw, roll, gy
    model = nn.model
    parts = {
        "classify (transitions)": lambda: model.transitions.predict(config_yaw, config_roll, config_gy),
        "classify (lines)": lambda: model.lines.predict(config_yaw, config_roll, config_gy),
        "network k=1": lambda: model.networks[1].predict(model.scale(config_yaw, config_roll, config_gy)),
    }
    for name, call in parts.items():
        print(f"  {name:<22} {best_time(call, 3) / gy.size * 1e6:8.3f} us/configuration")
    if args.train:
        from raildyn.contact.nn_training import train_model

        start = time.perf_counter()
        _, report = train_model(pair)
        print(f"training (DIFF data cached): {time.perf_counter() - start:.0f} s; "
              + ", ".join(f"k={k}: {row['result'].epochs} epochs {row['result'].seconds:.0f} s" for k, row in report.items()))


if __name__ == "__main__":
    main()
