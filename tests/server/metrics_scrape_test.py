"""uavtrack_server --metrics_address end to end: the real binary on loopback
ports, sessions driven from Python (created with the Python client, the
fixture log replayed into one by uavtrack_replay, scans sent on raw stubs, a
subscriber), GET /metrics scraped over HTTP, and the exposition parsed twice:
by a strict parser written here from the format's specification
(prometheus.io/docs/instrumenting/exposition_formats, "Text format details")
and by Debian's python3-prometheus-client's text parser. The values must be
what the test did.

ctest sets the environment (tests/CMakeLists.txt, MetricsScrape):
UAVTRACK_SERVER_BIN, UAVTRACK_REPLAY_BIN, and PYTHONPATH with the stubs.
"""

from __future__ import annotations

import math
import re
import struct
import sys
import tempfile
import unittest
import urllib.request
from pathlib import Path

import grpc
from prometheus_client.parser import text_string_to_metric_families

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "client" / "python"))

import uavtrack_client as uc  # noqa: E402
from uavtrack.v1 import perception_service_pb2 as pb  # noqa: E402
from uavtrack.v1 import perception_service_pb2_grpc as pb_grpc  # noqa: E402
from uavtrack_processes import Server, fixture_scans, replay  # noqa: E402

CONTENT_TYPE = "text/plain; version=0.0.4; charset=utf-8"
METRIC_NAME = r"[a-zA-Z_:][a-zA-Z0-9_:]*"
LABEL_NAME = r"[a-zA-Z_][a-zA-Z0-9_]*"
# A label value: any characters but an unescaped backslash, quote or line
# feed; the only escapes are \\, \" and \n.
LABEL_VALUE = r'(?:[^"\\\n]|\\[\\"n])*'
LABEL = rf'({LABEL_NAME})="({LABEL_VALUE})"'
# Go's ParseFloat, as the format says; what a server writes of it.
VALUE = r"[+-]?(?:Inf|NaN|(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)"
ONE_LABEL = rf'{LABEL_NAME}="{LABEL_VALUE}"'
SAMPLE = re.compile(rf"(?P<name>{METRIC_NAME})(?:\{{(?P<labels>(?:{ONE_LABEL},)*(?:{ONE_LABEL})?)\}})?"
                    rf" (?P<value>{VALUE})(?: (?P<timestamp>-?\d+))?")
TYPES = {"counter", "gauge", "histogram", "summary", "untyped"}


def unescape(value: str) -> str:
    return re.sub(r'\\([\\"n])', lambda m: "\n" if m.group(1) == "n" else m.group(1), value)


def family_of(sample: str, types: dict[str, str]) -> str:
    """The family a sample name belongs to: itself, or a histogram's base."""
    for suffix in ("_bucket", "_sum", "_count"):
        base = sample.removesuffix(suffix)
        if base != sample and types.get(base) == "histogram":
            return base
    return sample


def parse_strictly(text: str) -> dict[str, dict]:
    """{family: {"type", "help", "samples": {(name, ((label, value), ...)): float}}};
    AssertionError at the first line the format does not allow, and for a
    family without HELP and TYPE (the format allows that; this server must
    not), split into two groups, or with a sample twice."""
    if not text.endswith("\n"):
        raise AssertionError("the last line must end with a line feed")
    families: dict[str, dict] = {}
    types: dict[str, str] = {}
    finished: set[str] = set()
    current = None
    for number, line in enumerate(text.split("\n")[:-1], 1):
        where = f"line {number}: {line!r}"
        if match := re.fullmatch(rf"# (HELP|TYPE) ({METRIC_NAME}) (.*)", line):
            kind, name, rest = match.groups()
            if current is not None and name != current:
                finished.add(current)
            assert name not in finished, f"{where}: {name} is not one uninterrupted group"
            family = families.setdefault(name, {"samples": {}})
            assert not family["samples"], f"{where}: HELP and TYPE must come before the samples"
            assert kind.lower() not in family, f"{where}: a second {kind} line"
            if kind == "TYPE":
                assert rest in TYPES, f"{where}: no such type"
                types[name] = rest
                family["type"] = rest
            else:
                assert re.fullmatch(r"(?:[^\\]|\\[\\n])*", rest), f"{where}: a bad escape in the help"
                family["help"] = rest
            current = name
            continue
        match = SAMPLE.fullmatch(line)
        assert match is not None, f"{where}: not a sample line"
        name = match["name"]
        base = family_of(name, types)
        assert base == current, f"{where}: outside its family's group (HELP and TYPE first, no interruption)"
        assert "help" in families[base] and "type" in families[base], f"{where}: {base} lacks HELP or TYPE"
        labels = tuple((n, unescape(v)) for n, v in re.findall(LABEL, match["labels"] or ""))
        assert len({n for n, _ in labels}) == len(labels), f"{where}: a label twice"
        key = (name, labels)
        assert key not in families[base]["samples"], f"{where}: the same name and labels twice"
        families[base]["samples"][key] = float(match["value"].replace("Inf", "inf"))
    return families


def scrape(url: str) -> tuple[str, dict[str, dict]]:
    with urllib.request.urlopen(url, timeout=30) as response:
        assert response.status == 200, response.status
        assert response.headers["Content-Type"] == CONTENT_TYPE, response.headers["Content-Type"]
        text = response.read().decode("utf-8")
    return text, parse_strictly(text)


def value(families: dict[str, dict], name: str, **labels: str) -> float:
    family = families[family_of(name, {n: f["type"] for n, f in families.items()})]
    return family["samples"][(name, tuple(labels.items()))]


def scan(t_ns: int, sensor: str, points: int) -> pb.ScanMessage:
    """A scan of `points` points 5 to 6 m ahead, the sensor at the origin."""
    xyz = b"".join(struct.pack("<3f", 5.0 + 0.01 * i, 0.1 * (i % 7), 0.05 * (i % 3)) for i in range(points))
    return pb.ScanMessage(t_ns=t_ns, sensor_id=sensor, pose=pb.Pose(qw=1.0), xyz=xyz)


class MetricsScrapeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        cls.dir = Path(cls.enterClassContext(tempfile.TemporaryDirectory(prefix="uavtrack_metrics_")))
        cls.server = cls.enterClassContext(Server("--metrics_address=127.0.0.1:0"))
        line = cls.server.log.wait_for("metrics at ")
        cls.url = re.search(r"metrics at (http://127\.0\.0\.1:\d+/metrics)$", line).group(1)
        cls.first_text, cls.first = scrape(cls.url)
        cls.client = cls.enterClassContext(uc.connect(cls.server.address))
        cls.drive()

    @classmethod
    def drive(cls) -> None:
        """Two sessions: A replayed with the fixture log under a subscriber;
        B (re-order window 0) one scan accepted, one late, one malformed."""
        a = cls.client.create_session("S1")
        b = cls.client.create_session(pb.SessionConfig(reorder_window_ns=0))
        uc.write_ticket(cls.dir / "a.ticket", a)
        stub = pb_grpc.PerceptionServiceStub(cls.enterClassContext(grpc.insecure_channel(cls.server.address)))
        token = [("authorization", f"Bearer {b.access_token}")]

        def process(*scans: pb.ScanMessage) -> tuple[list[pb.TrackFrame], grpc.RpcError | None]:
            requests = [pb.ProcessRequest(session=pb.SessionRef(session_id=b.session_id))]
            requests += [pb.ProcessRequest(scan=s) for s in scans]
            frames: list[pb.TrackFrame] = []
            try:
                for frame in stub.Process(iter(requests), metadata=token, timeout=30):
                    frames.append(frame)
            except grpc.RpcError as error:
                return frames, error
            return frames, None

        with cls.client.subscribe(a) as subscription:
            cls.while_subscribed = scrape(cls.url)[1]
            replay(cls.server, cls.dir / "a.ticket", cls.dir / "a.csv")
            # Sensor "a" at 2 s, then a new sensor "b" at 1 s: late (OUT_OF_RANGE).
            cls.b_frames, cls.late = process(scan(2_000_000_000, "a", 40), scan(1_000_000_000, "b", 30))
            malformed = scan(3_000_000_000, "a", 1)
            malformed.xyz = malformed.xyz + b"\0"  # 13 bytes: not a multiple of 12
            _, cls.malformed = process(malformed)
            cls.driven_text, cls.driven = scrape(cls.url)
            cls.client.close_session(a)
            cls.a_frames = list(subscription)  # 60 frames fit the subscriber's queue of 64
        cls.final = scrape(cls.url)[1]

    def test_both_parsers_read_the_same_exposition(self) -> None:
        for text, strict in ((self.first_text, self.first), (self.driven_text, self.driven)):
            theirs = {f.name: f for f in text_string_to_metric_families(text)}
            # prometheus_client names a counter family without its _total.
            self.assertEqual({n.removesuffix("_total") for n in strict}, set(theirs))
            for name, family in strict.items():
                other = theirs[name.removesuffix("_total")]
                self.assertEqual(other.type, family["type"], name)
                self.assertEqual(other.documentation, family["help"].replace("\\n", "\n").replace("\\\\", "\\"))
                samples = {(s.name, tuple(sorted(s.labels.items()))): s.value for s in other.samples}
                self.assertEqual(samples, {(n, tuple(sorted(labels))): v
                                           for (n, labels), v in family["samples"].items()}, name)

    def test_every_metric_is_named_and_typed_as_the_service_documents(self) -> None:
        self.assertEqual({n: f["type"] for n, f in self.driven.items()}, {
            "uavtrack_scans_accepted_total": "counter",
            "uavtrack_scans_refused_total": "counter",
            "uavtrack_late_scans_total": "counter",
            "uavtrack_points_total": "counter",
            "uavtrack_detections_total": "counter",
            "uavtrack_scan_processing_seconds": "histogram",
            "uavtrack_subscriber_frames_dropped_total": "counter",
            "uavtrack_sessions_open": "gauge",
            "uavtrack_subscribers_open": "gauge",
        })

    def test_a_fresh_server_counts_nothing(self) -> None:
        for family in self.first.values():
            self.assertTrue(all(v == 0 for v in family["samples"].values()), family)

    def test_scans_accepted_and_refused_by_code_are_what_the_test_sent(self) -> None:
        self.assertEqual(self.late.code(), grpc.StatusCode.OUT_OF_RANGE, self.late.details())
        self.assertEqual(self.malformed.code(), grpc.StatusCode.INVALID_ARGUMENT, self.malformed.details())
        accepted = len(fixture_scans()) + 1  # the replay's and B's first
        self.assertEqual(value(self.driven, "uavtrack_scans_accepted_total"), accepted)
        refused = {labels: v for (_, labels), v in self.driven["uavtrack_scans_refused_total"]["samples"].items()}
        self.assertEqual(refused.pop((("code", "OUT_OF_RANGE"),)), 1)
        self.assertEqual(refused.pop((("code", "INVALID_ARGUMENT"),)), 1)
        self.assertTrue(refused and all(v == 0 for v in refused.values()), refused)
        self.assertEqual(value(self.driven, "uavtrack_late_scans_total"), 1)

    def test_points_and_detections_are_those_of_the_accepted_scans_and_the_frames(self) -> None:
        self.assertEqual(value(self.driven, "uavtrack_points_total"), sum(p for _, p in fixture_scans()) + 40)
        detections = sum(len(f.detections) for f in self.a_frames) + sum(len(f.detections) for f in self.b_frames)
        self.assertGreater(detections, 0)
        self.assertEqual(len(self.a_frames), len(fixture_scans()))
        self.assertEqual(value(self.driven, "uavtrack_detections_total"), detections)
        self.assertEqual(value(self.driven, "uavtrack_subscriber_frames_dropped_total"),
                         sum(f.dropped_before for f in self.a_frames))

    def test_the_processing_histogram_is_cumulative_and_counts_every_accepted_scan(self) -> None:
        samples = self.driven["uavtrack_scan_processing_seconds"]["samples"]
        buckets = sorted(((float(dict(labels)["le"].replace("Inf", "inf")), v)
                          for (name, labels), v in samples.items() if name.endswith("_bucket")))
        listed = [float(dict(labels)["le"].replace("Inf", "inf"))
                  for (name, labels), _ in samples.items() if name.endswith("_bucket")]
        self.assertEqual(listed, sorted(listed), "buckets in increasing order of le")
        self.assertEqual([b for b, _ in buckets], [0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, math.inf])
        counts = [v for _, v in buckets]
        self.assertEqual(counts, sorted(counts), "cumulative")
        count = value(self.driven, "uavtrack_scan_processing_seconds_count")
        self.assertEqual(counts[-1], count)
        self.assertEqual(count, value(self.driven, "uavtrack_scans_accepted_total"))
        self.assertGreater(value(self.driven, "uavtrack_scan_processing_seconds_sum"), 0)

    def test_open_sessions_and_subscribers_are_gauges_of_now(self) -> None:
        self.assertEqual(value(self.while_subscribed, "uavtrack_sessions_open"), 2)
        self.assertEqual(value(self.while_subscribed, "uavtrack_subscribers_open"), 1)
        self.assertEqual(value(self.driven, "uavtrack_subscribers_open"), 1)
        self.assertEqual(value(self.final, "uavtrack_sessions_open"), 1)  # A closed, B left open
        self.assertEqual(value(self.final, "uavtrack_subscribers_open"), 0)
        # Counters never go back when a session closes.
        self.assertEqual(value(self.final, "uavtrack_scans_accepted_total"),
                         value(self.driven, "uavtrack_scans_accepted_total"))

    def test_the_strict_parser_refuses_what_the_format_does_not_allow(self) -> None:
        good = "# HELP a_total A.\n# TYPE a_total counter\na_total{code=\"x\\\"y\"} 1\n"
        self.assertEqual(parse_strictly(good)["a_total"]["samples"], {("a_total", (("code", 'x"y'),)): 1.0})
        for bad in (good.rstrip("\n"),  # no final line feed
                    "a_total 1\n",  # no HELP or TYPE
                    good + "# HELP b B.\n# TYPE b gauge\nb 1\na_total{code=\"z\"} 1\n",  # a group interrupted
                    good + "a_total{code=\"x\\\"y\"} 2\n",  # a sample twice
                    good.replace("\\\"", "\\t"),  # an escape the format has not
                    good.replace("} 1", "} one"),  # not a number
                    "# TYPE a_total counter\n# TYPE a_total counter\n"):
            with self.assertRaises(AssertionError, msg=bad):
                parse_strictly(bad)


if __name__ == "__main__":
    unittest.main()
