"""The metrics deploy/demo.sh prints at its end, read back by Debian's
python3-prometheus-client text parser (an independent reader of the text
exposition format 0.0.4): everything after the line "demo: the server's
metrics (...):" must parse, and the counters must say what the demo did
against a server that served nothing before it: SCANS scans accepted and
processed, points counted, every session closed again.
  /usr/bin/python3 demo_metrics_check.py DEMO_OUTPUT SCANS
Exit 0 with a summary line, 1 naming what is wrong. Used by demo_test.sh
(ComposeDemoScript) and scripts/container-test.
"""

import sys

from prometheus_client.parser import text_string_to_metric_families

HEADER = "demo: the server's metrics ("


def metrics_text(demo_output: str) -> str:
    lines = demo_output.splitlines(keepends=True)
    starts = [i for i, line in enumerate(lines) if line.startswith(HEADER)]
    if len(starts) != 1:
        raise ValueError(f"expected one line starting {HEADER!r}, found {len(starts)}")
    return "".join(lines[starts[0] + 1:])


def samples(text: str) -> dict:
    values = {}
    for family in text_string_to_metric_families(text):
        for sample in family.samples:
            values[(sample.name, tuple(sorted(sample.labels.items())))] = sample.value
    return values


def check(demo_output: str, scans: int) -> str:
    values = samples(metrics_text(demo_output))

    def value(name):
        if (name, ()) not in values:
            raise ValueError(f"no unlabelled sample {name} in the printed metrics")
        return values[(name, ())]

    expected = {
        "uavtrack_scans_accepted_total": scans,
        "uavtrack_scan_processing_seconds_count": scans,
        "uavtrack_sessions_open": 0,
        "uavtrack_subscribers_open": 0,
    }
    for name, want in expected.items():
        if value(name) != want:
            raise ValueError(f"{name} is {value(name)}, expected {want}")
    if value("uavtrack_points_total") <= 0:
        raise ValueError(f"uavtrack_points_total is {value('uavtrack_points_total')}, expected > 0")
    return (f"{len(values)} samples parsed; uavtrack_scans_accepted_total {scans}, "
            f"uavtrack_points_total {value('uavtrack_points_total'):g}, uavtrack_sessions_open 0")


def main() -> int:
    if len(sys.argv) != 3:
        print("usage: demo_metrics_check.py DEMO_OUTPUT SCANS", file=sys.stderr)
        return 2
    with open(sys.argv[1], encoding="utf-8") as f:
        output = f.read()
    try:
        print("demo metrics:", check(output, int(sys.argv[2])))
    except ValueError as error:
        print(f"demo metrics: FAIL: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
