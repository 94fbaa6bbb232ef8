"""The project's programs as child processes for the Python client's tests:
uavtrack_server on an ephemeral loopback port, its event log read as it is
written, and uavtrack_replay streaming a recorded log into a session.

The binaries come from the environment tests/CMakeLists.txt sets:
UAVTRACK_SERVER_BIN, UAVTRACK_REPLAY_BIN; UAVTRACK_SOURCE_DIR is the tree.
"""

from __future__ import annotations

import os
import queue
import re
import signal
import subprocess
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import IO

SOURCE_DIR = Path(os.environ.get("UAVTRACK_SOURCE_DIR", Path(__file__).resolve().parents[3]))
# 60 scans of a simulated flight (tests/fixtures/ros/make_source_log.py), the
# log the C++ end-to-end tests replay too (tests/client/end_to_end_test.cc).
FIXTURE_LOG = SOURCE_DIR / "tests/fixtures/ros/source_log"
WAIT_S = 30.0  # for a line that must come: a bound against a hang, never a pace


def binary(name: str) -> str:
    path = os.environ.get(name)
    if not path or not os.access(path, os.X_OK):
        raise RuntimeError(f"{name} must name the built binary (ctest sets it; tests/CMakeLists.txt): {path!r}")
    return path


def _pump(stream: IO[str], lines: queue.Queue[str | None], kept: list[str]) -> None:
    for line in stream:
        kept.append(line)
        lines.put(line.rstrip("\n"))
    lines.put(None)


class LineReader:
    """A child's output stream read on a thread, line by line."""

    def __init__(self, stream: IO[str]) -> None:
        self._stream = stream
        self._lines: queue.Queue[str | None] = queue.Queue()
        self.kept: list[str] = []
        self._thread = threading.Thread(target=_pump, args=(stream, self._lines, self.kept), daemon=True)
        self._thread.start()

    def close(self) -> None:
        """Once the child has exited: reads to the end and closes the stream."""
        self._thread.join(timeout=WAIT_S)
        self._stream.close()

    def next_line(self) -> str | None:
        """The next line; None at the end of the stream or after WAIT_S."""
        try:
            return self._lines.get(timeout=WAIT_S)
        except queue.Empty:
            return None

    def wait_for(self, text: str) -> str:
        """The next line containing `text`; AssertionError with everything
        read when the stream ends or stays silent first."""
        while (line := self.next_line()) is not None:
            if text in line:
                return line
        raise AssertionError(f"no line with {text!r} in:\n{self.text()}")

    def text(self) -> str:
        return "".join(self.kept)


class Server:
    """uavtrack_server on 127.0.0.1, on the port it picks, with `flags`
    added; stop() ends it with SIGTERM, the context's exit kills it."""

    def __init__(self, *flags: str) -> None:
        command = [binary("UAVTRACK_SERVER_BIN"), "--address=127.0.0.1:0", "--shutdown_grace=1s", *flags]
        self.process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        assert self.process.stdout is not None and self.process.stderr is not None
        self._stdout = LineReader(self.process.stdout)
        self.log = LineReader(self.process.stderr)  # the event log (docs/service.md)
        first = self._stdout.next_line() or ""
        match = re.match(r"listening on port (\d+)", first)
        if match is None:
            self.process.kill()
            raise RuntimeError(f"uavtrack_server printed {first!r}, not 'listening on port N':\n{self.log.text()}")
        self.address = f"127.0.0.1:{match.group(1)}"

    def stop(self) -> int:
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
        return self.process.wait(timeout=WAIT_S)

    def __enter__(self) -> Server:
        return self

    def __exit__(self, *exc: object) -> None:
        if self.process.poll() is None:
            self.process.kill()
        self.process.wait()
        self._stdout.close()
        self.log.close()


@dataclass(frozen=True)
class TrackRow:
    """One row of the tools' track CSV (docs/formats.md, "Tracks CSV")."""

    t_ns: int
    track_id: int
    position: tuple[float, float, float]
    velocity: tuple[float, float, float]
    status: str


def read_tracks_csv(path: Path) -> list[TrackRow]:
    """The rows of a track CSV; numbers parsed with float(), which rounds
    correctly, so the shortest round-trip text they are written in gives back
    the very doubles."""
    lines = path.read_text().splitlines()
    if not lines or lines[0] != "t_ns,track_id,x,y,z,vx,vy,vz,status":
        raise AssertionError(f"{path}: not a track CSV header: {lines[:1]}")
    rows = []
    for line in lines[1:]:
        t, track_id, x, y, z, vx, vy, vz, status = line.split(",")
        rows.append(TrackRow(int(t), int(track_id), (float(x), float(y), float(z)),
                             (float(vx), float(vy), float(vz)), status))
    return rows


def replay(server: Server, ticket_path: Path, tracks_out: Path) -> str:
    """uavtrack_replay of the fixture log into the ticket's session as fast as
    the server answers; its output. AssertionError when it fails."""
    command = [binary("UAVTRACK_REPLAY_BIN"), "--server", server.address, "--ticket", str(ticket_path), "--log",
               str(FIXTURE_LOG), "--speed", "0", "--tracks_out", str(tracks_out)]
    result = subprocess.run(command, capture_output=True, text=True, timeout=120)
    if result.returncode != 0:
        raise AssertionError(f"{' '.join(command)} exited {result.returncode}:\n{result.stdout}{result.stderr}")
    return result.stdout + result.stderr


def fixture_scans() -> list[tuple[int, int]]:
    """(t_ns, points) of each scan of the fixture log, from its scans.csv and
    the POINTS line of each PCD header (docs/formats.md, "PCD files")."""
    scans = []
    for line in (FIXTURE_LOG / "scans.csv").read_text().splitlines()[1:]:
        _, t_ns, file = line.split(",")
        with open(FIXTURE_LOG / file, "rb") as pcd:
            header = pcd.read(1024).split(b"\nDATA ")[0].decode()
        points = next(int(f.split()[1]) for f in header.splitlines() if f.startswith("POINTS "))
        scans.append((int(t_ns), points))
    return scans


def make_certificates(directory: Path) -> dict[str, str]:
    """PEM files made with the openssl command: a CA ("ca.pem"), a server
    certificate it signed that names only DNS:localhost ("server.pem",
    "server.key"), a client certificate it signed ("client.pem",
    "client.key") and one signed by another CA ("stranger.pem",
    "stranger.key"). Keys are P-256, valid for two days."""
    def run(*arguments: str) -> None:
        subprocess.run(["openssl", *arguments], check=True, capture_output=True, cwd=directory, timeout=WAIT_S)

    def key_and_request(name: str) -> None:
        run("req", "-new", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
            f"{name}.key", "-out", f"{name}.csr", "-subj", f"/CN={name}")

    for ca in ("ca", "other_ca"):
        run("req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
            f"{ca}.key", "-out", f"{ca}.pem", "-days", "2", "-subj", f"/CN=uavtrack test {ca}")
    (directory / "server.ext").write_text("subjectAltName=DNS:localhost\nextendedKeyUsage=serverAuth\n")
    (directory / "client.ext").write_text("extendedKeyUsage=clientAuth\n")
    for name, ca, extensions, serial in (("server", "ca", "server.ext", "2"), ("client", "ca", "client.ext", "3"),
                                         ("stranger", "other_ca", "client.ext", "4")):
        key_and_request(name)
        run("x509", "-req", "-in", f"{name}.csr", "-CA", f"{ca}.pem", "-CAkey", f"{ca}.key", "-set_serial", serial,
            "-days", "2", "-extfile", extensions, "-out", f"{name}.pem")
    files = ("ca.pem", "server.pem", "server.key", "client.pem", "client.key", "stranger.pem", "stranger.key")
    return {name: str(directory / name) for name in files}
