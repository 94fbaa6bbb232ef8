#!/usr/bin/python3
"""uavtrack_client (client/python) against the real uavtrack_server: a session
created from Python, fed the fixture log by uavtrack_replay, subscribed to
from Python. The frames Python receives must be the ones the replay got back
on its own Process stream (its --tracks_out CSV, bit for bit), the counters
those of the log, and every refusal the documented exception."""

from __future__ import annotations

import shutil
import stat
import tempfile
import threading
import unittest
from pathlib import Path

import grpc

import uavtrack_client as uc
from uavtrack.v1 import tracker_config_pb2
from uavtrack_processes import FIXTURE_LOG, Server, fixture_scans, make_certificates, read_tracks_csv, replay


def track_rows(frames: list[uc.Frame]) -> list[tuple[int, int, tuple[float, ...], tuple[float, ...], str]]:
    """The frames' tracks as the track CSV lists them: every track of every
    frame, in frame order, by increasing id within one."""
    return [(f.t_ns, t.track_id, (t.position.x, t.position.y, t.position.z),
             (t.velocity.x, t.velocity.y, t.velocity.z), str(t.status)) for f in frames for t in f.tracks]


class RowsTestCase(unittest.TestCase):
    def assert_rows_equal(self, got: list[object], want: list[object]) -> None:
        """Equal lists, a mismatch reported by its first row (unittest's own
        diff of thousands of rows takes minutes)."""
        for index, (got_row, want_row) in enumerate(zip(got, want)):
            self.assertEqual(got_row, want_row, f"first difference at row {index}")
        self.assertEqual(len(got), len(want), "row counts")


class ReplayedSessionTest(RowsTestCase):
    """One session, created with preset S1 and followed from creation to close."""

    @classmethod
    def setUpClass(cls) -> None:
        cls.dir = Path(cls.enterClassContext(tempfile.TemporaryDirectory(prefix="uavtrack_python_")))
        cls.server = cls.enterClassContext(Server())
        cls.client = cls.enterClassContext(uc.connect(cls.server.address))
        cls.ticket = cls.client.create_session("S1")
        cls.ticket_path = cls.dir / "ticket"
        uc.write_ticket(cls.ticket_path, cls.ticket)
        with cls.client.subscribe(cls.ticket_path) as subscription:
            cls.stats_while_subscribed = cls.client.get_stats(cls.ticket)
            cls.replay_output = replay(cls.server, cls.ticket_path, cls.dir / "replay.csv")
            cls.stats = cls.client.get_stats(cls.ticket)
            cls.listed = cls.client.list_sessions()
            cls.info = cls.client.get_session(cls.ticket)
            cls.client.close_session(cls.ticket)
            # The server keeps 64 frames per subscriber and the log has 60:
            # read after the close, none is lost, and the close ends the stream.
            cls.frames = list(subscription)
            cls.subscription = subscription

    def test_the_ticket_file_is_the_cpp_clients_format(self) -> None:
        self.assertEqual(self.ticket_path.read_text(),
                         f"{self.ticket.session_id} {self.ticket.access_token} {self.ticket.owner_address}\n")
        self.assertEqual(stat.S_IMODE(self.ticket_path.stat().st_mode), 0o600)
        self.assertEqual(uc.read_ticket(self.ticket_path), self.ticket)
        self.assertEqual(self.ticket.owner_address, self.server.address)
        self.assertTrue(self.ticket.session_id.endswith("@" + self.server.address), self.ticket.session_id)
        self.assertNotIn(self.ticket.access_token, repr(self.ticket))

    def test_python_gets_one_frame_per_scan_in_scan_order(self) -> None:
        self.assertIn(f"replayed 60 scans to session {self.ticket.session_id}: 60 frames", self.replay_output)
        self.assert_rows_equal([f.t_ns for f in self.frames], [t for t, _ in fixture_scans()])
        self.assertTrue(all(f.dropped_before == 0 for f in self.frames))
        self.assertTrue(all(f.sensor_id == "" for f in self.frames))

    def test_python_gets_exactly_the_tracks_the_replay_got_back(self) -> None:
        want = [(r.t_ns, r.track_id, r.position, r.velocity, r.status)
                for r in read_tracks_csv(self.dir / "replay.csv")]
        self.assertGreater(len(want), 50)  # S1 confirms tracks within the log's 6 s
        self.assertIn("confirmed", {row[4] for row in want})
        self.assert_rows_equal(track_rows(self.frames), want)  # floats compared bit for bit

    def test_tracks_carry_a_symmetric_six_by_six_covariance(self) -> None:
        tracks = [t for f in self.frames for t in f.tracks]
        self.assertTrue(tracks)
        for track in tracks:
            self.assertIsInstance(track.status, uc.TrackStatus)
            self.assertEqual([len(row) for row in track.covariance], [6] * 6)
            for i in range(6):
                self.assertGreater(track.covariance[i][i], 0.0)
                for j in range(6):
                    self.assertEqual(track.covariance[i][j], track.covariance[j][i])

    def test_frames_carry_the_logs_ego_poses(self) -> None:
        lines = (FIXTURE_LOG / "ego_poses.txt").read_text().splitlines()
        poses = [line.split() for line in lines if line and not line.startswith("#")]
        self.assertEqual(len(poses), len(self.frames))
        for frame, fields in zip(self.frames, poses):
            t_s, x, y, z, qx, qy, qz, qw = (float(v) for v in fields)
            pose = frame.sensor_pose
            assert pose is not None
            self.assertEqual((pose.x, pose.y, pose.z, pose.qw, pose.qx, pose.qy, pose.qz), (x, y, z, qw, qx, qy, qz))
            self.assertAlmostEqual(frame.t_ns / 1e9, t_s, places=6)

    def test_stats_count_the_logs_scans_points_and_the_frames_detections(self) -> None:
        scans = fixture_scans()
        self.assertEqual(self.stats.scans, 60)
        self.assertEqual(self.stats.frames, 60)
        self.assertEqual(self.stats.points, sum(points for _, points in scans))
        self.assertEqual(self.stats.detections, sum(len(f.detections) for f in self.frames))
        self.assertEqual(self.stats.live_tracks, len(self.frames[-1].tracks))
        self.assertEqual((self.stats.rejected_scans, self.stats.late_scans, self.stats.sensors), (0, 0, 1))
        self.assertEqual(self.stats.subscribers, 1)
        self.assertEqual(self.stats.frames_dropped_for_subscribers, 0)
        self.assertTrue(0 < self.stats.processing_us_p50 <= self.stats.processing_us_p99, self.stats)
        self.assertEqual((self.stats_while_subscribed.scans, self.stats_while_subscribed.subscribers), (0, 1))
        self.assertEqual(self.info.stats, self.stats)

    def test_the_session_is_listed_with_its_resolved_config(self) -> None:
        self.assertIn(self.ticket.session_id, [s.session_id for s in self.listed])
        listed = next(s for s in self.listed if s.session_id == self.ticket.session_id)
        self.assertIsNone(listed.stats)
        self.assertEqual(listed.config.detector.preset, "S1")
        self.assertEqual(listed.config.reorder_window_ns, 200_000_000)  # the server's default
        self.assertEqual(self.info.config, listed.config)

    def test_closing_the_session_ends_the_subscription_and_the_session(self) -> None:
        self.assertEqual(self.subscription.end_reason, "closed")
        self.assertEqual(list(self.subscription), [])  # stays ended
        with self.assertRaises(uc.SessionNotFoundError) as raised:
            self.client.get_stats(self.ticket)
        self.assertEqual(raised.exception.code, grpc.StatusCode.NOT_FOUND)
        self.assertIn(f"GetStats of session {self.ticket.session_id} at {self.server.address}: NOT_FOUND",
                      str(raised.exception))
        self.assertNotIn(self.ticket.session_id, [s.session_id for s in self.client.list_sessions()])


class MessageMirrorTest(unittest.TestCase):
    """The dataclasses keep every field of the messages they mirror, so a
    field added to the protocol cannot be silently dropped here."""

    def test_session_stats_has_every_field_of_the_message(self) -> None:
        from uavtrack.v1 import perception_service_pb2 as pb
        message_fields = [f.name for f in pb.SessionStatsMessage.DESCRIPTOR.fields]
        self.assertEqual(sorted(message_fields), sorted(uc.SessionStats.__dataclass_fields__))
        message = pb.SessionStatsMessage(**{name: i + 1 for i, name in enumerate(message_fields)})
        stats = uc.SessionStats.from_message(message)
        for i, name in enumerate(message_fields):
            self.assertEqual(getattr(stats, name), i + 1, name)


class RefusalsTest(unittest.TestCase):
    """What goes wrong, as the documented exceptions."""

    @classmethod
    def setUpClass(cls) -> None:
        cls.dir = Path(cls.enterClassContext(tempfile.TemporaryDirectory(prefix="uavtrack_python_")))
        cls.server = cls.enterClassContext(Server())
        cls.client = cls.enterClassContext(uc.connect(cls.server.address))

    def test_a_wrong_token_is_refused_naming_the_status_and_the_session(self) -> None:
        ticket = self.client.create_session()
        wrong = uc.Ticket(ticket.session_id, "0" * 32, ticket.owner_address)
        for call in (self.client.subscribe, self.client.get_stats, self.client.get_session, self.client.close_session):
            with self.subTest(call=call.__name__), self.assertRaises(uc.TokenRefusedError) as raised:
                call(wrong)
            self.assertIsInstance(raised.exception, uc.ServiceError)
            self.assertEqual(raised.exception.code, grpc.StatusCode.PERMISSION_DENIED)
            self.assertEqual(raised.exception.session_id, ticket.session_id)
            self.assertIn(f"of session {ticket.session_id} at {self.server.address}: PERMISSION_DENIED",
                          str(raised.exception))
            self.assertIn("wrong or missing access token", str(raised.exception))
            self.assertNotIn("0" * 32, str(raised.exception))
        self.assertEqual(self.client.get_stats(ticket).subscribers, 0)  # the session is untouched
        self.client.close_session(ticket)

    def test_ticket_files_that_cannot_be_used_name_the_file(self) -> None:
        missing = self.dir / "no_such_ticket"
        with self.assertRaises(uc.TicketError) as raised:
            self.client.subscribe(missing)
        self.assertEqual(str(raised.exception), f'ticket "{missing}": cannot read: No such file or directory')
        for text in ("", "one-field\n", "a b c d\n", "a b\nc\n"):
            bad = self.dir / "bad_ticket"
            bad.write_text(text)
            with self.subTest(text=text), self.assertRaises(uc.TicketError) as raised:
                uc.read_ticket(bad)
            self.assertIn(f'ticket "{bad}": expected one line', str(raised.exception))
        two_fields = self.dir / "two_fields"
        two_fields.write_text("s1-x@h:1 token\n")
        self.assertEqual(uc.read_ticket(two_fields), uc.Ticket("s1-x@h:1", "token", ""))

    def test_an_unknown_session_and_an_unknown_preset(self) -> None:
        unknown = uc.Ticket(f"s999-00000000@{self.server.address}", "token", self.server.address)
        with self.assertRaises(uc.SessionNotFoundError):
            self.client.subscribe(unknown)
        with self.assertRaises(uc.InvalidRequestError) as raised:
            self.client.create_session("NO_SUCH_PRESET")
        self.assertIn(f"CreateSession at {self.server.address}: INVALID_ARGUMENT", str(raised.exception))
        self.assertIn("known presets", str(raised.exception))

    def test_connection_options_that_cannot_work_are_refused_at_once(self) -> None:
        with self.assertRaisesRegex(uc.ConnectionConfigError, "tls_cert and tls_key go together"):
            uc.connect(self.server.address, tls_ca="ca.pem", tls_cert="c.pem")
        with self.assertRaisesRegex(uc.ConnectionConfigError, "tls_cert and tls_key need tls_ca"):
            uc.connect(self.server.address, tls_cert="c.pem", tls_key="k.pem")
        with self.assertRaisesRegex(uc.ConnectionConfigError, f'tls_ca: cannot read "{self.dir}/ca.pem"'):
            uc.connect(self.server.address, tls_ca=str(self.dir / "ca.pem"))

    def test_an_unreachable_server_is_unavailable(self) -> None:
        with Server() as gone:
            address = gone.address
            self.assertEqual(gone.stop(), 0)
        with uc.connect(address) as client, self.assertRaises(uc.ServerUnavailableError) as raised:
            client.list_sessions()
        self.assertIn(f"ListSessions at {address}: UNAVAILABLE", str(raised.exception))


class SessionConfigTest(unittest.TestCase):
    """Sessions made from config files and fields, as the C++ flags make them."""

    @classmethod
    def setUpClass(cls) -> None:
        cls.dir = Path(cls.enterClassContext(tempfile.TemporaryDirectory(prefix="uavtrack_python_config_")))
        cls.server = cls.enterClassContext(Server())
        cls.client = cls.enterClassContext(uc.connect(cls.server.address))

    def test_config_files_and_fields_reach_the_session(self) -> None:
        detector = self.dir / "detector.txt"
        detector.write_text('preset: "B_s"\nclustering { eps0: 0.9 }\n')
        tracker = self.dir / "tracker.json"
        tracker.write_text('{"association": "ASSOCIATION_HUNGARIAN", "management": {"confirmHits": 4}}')
        config = uc.session_config("S1", detector_config=detector, tracker_config=tracker,
                                   expected_sensors=["left", "right"], reorder_window_ns=50_000_000)
        ticket = self.client.create_session(config)
        resolved = self.client.get_session(ticket).config
        self.assertEqual((resolved.detector.preset, resolved.detector.clustering.eps0), ("B_s", 0.9))
        self.assertEqual(resolved.tracker.association, tracker_config_pb2.ASSOCIATION_HUNGARIAN)
        self.assertEqual(resolved.tracker.management.confirm_hits, 4)
        self.assertEqual(list(resolved.expected_sensors), ["left", "right"])
        self.assertEqual(resolved.reorder_window_ns, 50_000_000)
        self.client.close_session(ticket)

    def test_config_files_that_cannot_be_used_name_the_file(self) -> None:
        bad = self.dir / "bad.txt"
        bad.write_text("clustering {\n  no_such_field: 1\n}\n")
        with self.assertRaisesRegex(uc.ConfigFileError, f'^config "{bad}": 2:.*no_such_field'):
            uc.session_config(detector_config=bad)
        missing = self.dir / "missing.json"
        with self.assertRaises(uc.ConfigFileError) as raised:
            uc.session_config(tracker_config=missing)
        self.assertEqual(str(raised.exception), f'config "{missing}": cannot read: No such file or directory')


class SubscriptionTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        cls.server = cls.enterClassContext(Server())
        cls.client = cls.enterClassContext(uc.connect(cls.server.address))

    def test_closing_a_subscription_ends_its_stream_on_the_server(self) -> None:
        ticket = self.client.create_session()
        subscription = self.client.subscribe(ticket)
        self.server.log.wait_for(f"session {ticket.session_id}: SubscribeTracks stream opened (1 open)")
        self.assertEqual(self.client.get_stats(ticket).subscribers, 1)
        subscription.close()
        self.assertEqual(list(subscription), [])
        self.assertIsNone(subscription.end_reason)  # the session did not end
        self.server.log.wait_for(f"session {ticket.session_id}: SubscribeTracks stream ended")
        self.assertEqual(self.client.get_stats(ticket).subscribers, 0)
        self.client.close_session(ticket)

    def test_close_from_another_thread_ends_a_blocked_iteration(self) -> None:
        ticket = self.client.create_session()
        with self.client.subscribe(ticket) as subscription:
            got: list[list[uc.Frame]] = []
            reader = threading.Thread(target=lambda: got.append(list(subscription)))
            reader.start()
            subscription.close()
            reader.join(timeout=30)
            self.assertFalse(reader.is_alive())
        self.assertEqual(got, [[]])
        self.client.close_session(ticket)

    def test_a_server_shutting_down_ends_the_iteration_with_unavailable(self) -> None:
        with Server() as server, uc.connect(server.address) as client:
            ticket = client.create_session()
            with client.subscribe(ticket) as subscription:
                self.assertEqual(server.stop(), 0)
                with self.assertRaises(uc.ServerUnavailableError) as raised:
                    next(subscription)
        self.assertIn(f"SubscribeTracks of session {ticket.session_id}", str(raised.exception))


class OwnerReplicaTest(unittest.TestCase):
    """Two replicas: a session made on A, the client pointed at B."""

    def test_calls_go_to_the_owner_the_ticket_or_the_other_replica_names(self) -> None:
        with Server() as a, Server() as b, uc.connect(a.address) as at_a:
            ticket = at_a.create_session()
            without_owner = uc.Ticket(ticket.session_id, ticket.access_token)  # a two-field ticket file
            for name, used in (("owner in the ticket", ticket), ("owner from B's refusal", without_owner)):
                with self.subTest(name), uc.connect(b.address) as at_b:
                    # B has no such session: only a call that reached A succeeds.
                    self.assertNotIn(ticket.session_id, [s.session_id for s in at_b.list_sessions()])
                    with at_b.subscribe(used) as subscription:
                        self.assertEqual(subscription.address, a.address)
                        self.assertEqual(at_b.get_stats(used).subscribers, 1)
                a.log.wait_for(f"session {ticket.session_id}: SubscribeTracks stream ended")
            at_a.close_session(ticket)

    def test_an_owner_advertised_as_any_address_is_not_dialled(self) -> None:
        with Server() as a, uc.connect(a.address) as client:
            made = client.create_session()
            for any_address in ("0.0.0.0:1", "[::]:1"):  # nothing listens on port 1
                ticket = uc.Ticket(made.session_id, made.access_token, any_address)
                self.assertEqual(client.get_stats(ticket).scans, 0)  # asked at the server given
            client.close_session(made)


@unittest.skipUnless(shutil.which("openssl"), "needs the openssl command (Debian package openssl) for certificates")
class MutualTlsTest(unittest.TestCase):
    """A server that asks for client certificates of its CA, its own naming
    only "localhost" while it is dialled at 127.0.0.1."""

    @classmethod
    def setUpClass(cls) -> None:
        directory = Path(cls.enterClassContext(tempfile.TemporaryDirectory(prefix="uavtrack_python_tls_")))
        cls.pem = make_certificates(directory)
        cls.server = cls.enterClassContext(Server(f"--tls_cert={cls.pem['server.pem']}",
                                                  f"--tls_key={cls.pem['server.key']}",
                                                  f"--tls_client_ca={cls.pem['ca.pem']}"))

    def connect(self, **tls: str) -> uc.Client:
        return self.enterContext(uc.connect(self.server.address, **tls))

    def test_a_client_with_the_cas_certificate_uses_sessions(self) -> None:
        client = self.connect(tls_ca=self.pem["ca.pem"], tls_cert=self.pem["client.pem"],
                              tls_key=self.pem["client.key"], tls_server_name="localhost")
        ticket = client.create_session()
        with client.subscribe(ticket) as subscription:
            self.assertEqual(client.get_stats(ticket).subscribers, 1)
            client.close_session(ticket)
            self.assertEqual(list(subscription), [])
        self.assertEqual(subscription.end_reason, "closed")

    def test_clients_the_server_or_the_client_does_not_trust_are_refused(self) -> None:
        refused = {
            "plain text": {},
            "no client certificate": {"tls_ca": self.pem["ca.pem"], "tls_server_name": "localhost"},
            "another CA's client": {"tls_ca": self.pem["ca.pem"], "tls_cert": self.pem["stranger.pem"],
                                    "tls_key": self.pem["stranger.key"], "tls_server_name": "localhost"},
            "a name the certificate lacks": {"tls_ca": self.pem["ca.pem"], "tls_cert": self.pem["client.pem"],
                                             "tls_key": self.pem["client.key"]},
        }
        for name, tls in refused.items():
            with self.subTest(name), self.assertRaises(uc.ServerUnavailableError):
                self.connect(**tls).list_sessions()


if __name__ == "__main__":
    unittest.main()
