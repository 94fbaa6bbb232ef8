#!/usr/bin/python3
"""client/python/examples/print_tracks.py as a user runs it, against a live
session of the real server fed by uavtrack_replay: its lines are the
replay's tracks (--tracks_out) to the precision it prints, it exits 0 when
the session closes, 130 on Ctrl-C with its stream closed, 1 naming what is
wrong, and --help says how to use it."""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import uavtrack_client as uc
from uavtrack_processes import SOURCE_DIR, WAIT_S, LineReader, Server, read_tracks_csv, replay

EXAMPLE = SOURCE_DIR / "client/python/examples/print_tracks.py"
TRACK_LINE = re.compile(r"t=(\d+)\.(\d{9}) track (\d+) (\w+) pos (\S+) (\S+) (\S+) m vel (\S+) (\S+) (\S+) m/s")


class Example:
    """print_tracks.py running, its stdout read line by line."""

    def __init__(self, *arguments: str) -> None:
        self.process = subprocess.Popen([sys.executable, str(EXAMPLE), *arguments], stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE, text=True)
        assert self.process.stdout is not None and self.process.stderr is not None
        self.stdout = LineReader(self.process.stdout)
        self.stderr = LineReader(self.process.stderr)

    def finish(self) -> tuple[int, list[str], str]:
        """Exit code, the stdout lines not read yet, stderr."""
        code = self.process.wait(timeout=WAIT_S)
        lines = []
        while (line := self.stdout.next_line()) is not None:
            lines.append(line)
        self.stdout.close()
        self.stderr.close()
        return code, lines, self.stderr.text()


class PrintTracksTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        cls.dir = Path(cls.enterClassContext(tempfile.TemporaryDirectory(prefix="uavtrack_print_tracks_")))
        cls.server = cls.enterClassContext(Server())
        cls.client = cls.enterClassContext(uc.connect(cls.server.address))

    def new_ticket(self, name: str) -> tuple[uc.Ticket, Path]:
        ticket = self.client.create_session("S1")
        path = self.dir / name
        uc.write_ticket(path, ticket)
        return ticket, path

    def test_help_says_what_it_does_its_output_and_exit_codes(self) -> None:
        result = subprocess.run([sys.executable, str(EXAMPLE), "--help"], capture_output=True, text=True,
                                timeout=WAIT_S)
        self.assertEqual(result.returncode, 0, result.stderr)
        for text in ("--ticket FILE", "--server", "--tls_ca", "one line per track", "Exit codes", "130"):
            self.assertIn(text, result.stdout)
        missing = subprocess.run([sys.executable, str(EXAMPLE)], capture_output=True, text=True, timeout=WAIT_S)
        self.assertEqual(missing.returncode, 2)
        self.assertIn("--ticket", missing.stderr)

    def test_prints_the_replays_tracks_and_exits_0_when_the_session_closes(self) -> None:
        ticket, path = self.new_ticket("ticket")
        # --server names nothing: the ticket's owner is where it must go.
        example = Example("--ticket", str(path), "--server", "127.0.0.1:1")
        self.assertEqual(example.stdout.wait_for("subscribed to session"), f"subscribed to session {ticket.session_id}")
        replay(self.server, path, self.dir / "replay.csv")
        self.client.close_session(ticket)
        code, lines, stderr = example.finish()
        self.assertEqual(code, 0, stderr)
        self.assertEqual(lines[-1], f"session {ticket.session_id} ended: closed")
        want = read_tracks_csv(self.dir / "replay.csv")
        self.assertGreater(len(want), 50)
        self.assertEqual(len(lines) - 1, len(want), "one line per track per frame")
        for line, row in zip(lines, want):
            match = TRACK_LINE.fullmatch(line)
            assert match is not None, line
            seconds, nanoseconds, track_id, status, *numbers = match.groups()
            self.assertEqual((int(seconds) * 10**9 + int(nanoseconds), int(track_id), status),
                             (row.t_ns, row.track_id, row.status), line)
            for printed, value, half_unit in zip(numbers, row.position + row.velocity, [5e-4] * 3 + [5e-3] * 3):
                self.assertLessEqual(abs(float(printed) - value), half_unit + 1e-9, line)

    def test_ctrl_c_exits_130_and_ends_its_stream(self) -> None:
        ticket, path = self.new_ticket("ticket_interrupted")
        example = Example("--ticket", str(path))
        example.stdout.wait_for("subscribed to session")
        self.server.log.wait_for(f"session {ticket.session_id}: SubscribeTracks stream opened")
        example.process.send_signal(signal.SIGINT)
        code, lines, stderr = example.finish()
        self.assertEqual((code, lines, stderr), (130, [], ""))
        self.server.log.wait_for(f"session {ticket.session_id}: SubscribeTracks stream ended")
        self.assertEqual(self.client.get_stats(ticket).subscribers, 0)
        self.client.close_session(ticket)

    def test_a_reader_that_leaves_ends_it_quietly_with_141(self) -> None:
        ticket, path = self.new_ticket("ticket_head")
        pipeline = subprocess.Popen(["bash", "-c", 'set -o pipefail; "$0" "$1" --ticket "$2" | head -n 2',
                                     sys.executable, str(EXAMPLE), str(path)],
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        assert pipeline.stdout is not None and pipeline.stderr is not None
        stdout, stderr = LineReader(pipeline.stdout), LineReader(pipeline.stderr)
        # head passes nothing on before it ends (it buffers): the server's
        # log says when the example is subscribed.
        self.server.log.wait_for(f"session {ticket.session_id}: SubscribeTracks stream opened")
        replay(self.server, path, self.dir / "replay_head.csv")  # far more than a pipe holds
        self.assertEqual(pipeline.wait(timeout=WAIT_S), 141)
        self.assertEqual(stdout.next_line(), f"subscribed to session {ticket.session_id}")
        self.assertRegex(stdout.next_line() or "", TRACK_LINE)
        stdout.close()
        stderr.close()
        self.assertEqual(stderr.text(), "")
        self.server.log.wait_for(f"session {ticket.session_id}: SubscribeTracks stream ended")
        self.client.close_session(ticket)

    def test_errors_exit_1_naming_the_ticket_or_the_refusal(self) -> None:
        missing = self.dir / "no_ticket"
        code, _, stderr = Example("--ticket", str(missing)).finish()
        self.assertEqual((code, stderr), (1, f'error: ticket "{missing}": cannot read: No such file or directory\n'))
        ticket, _ = self.new_ticket("unused")
        wrong = self.dir / "wrong_token"
        uc.write_ticket(wrong, uc.Ticket(ticket.session_id, "f" * 32, ticket.owner_address))
        code, _, stderr = Example("--ticket", str(wrong)).finish()
        self.assertEqual(code, 1)
        self.assertTrue(stderr.startswith(f"error: SubscribeTracks of session {ticket.session_id} at "
                                          f"{self.server.address}: PERMISSION_DENIED: "), stderr)
        self.client.close_session(ticket)


if __name__ == "__main__":
    unittest.main()
