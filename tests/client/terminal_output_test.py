#!/usr/bin/python3
"""The ground station's table and the replay's progress bar on real terminals.

Debian's tmux, on a socket of this run's own, gives panes of 60 and 80
columns; the ground station runs in one with --table on, following two
sessions of a real server, and the replay runs in another. What the panes
show (capture-pane) is checked at each step: no line reaches the width, no
line wrapped (joined with -J, none is longer either), the header over its
values, as many rows as the status lines count (nothing left of a drawing
with more tracks; with more than the pane holds, the rows shown and the
"... and N more tracks" line add up to it), confirmed tracks first, STALE
once a feed stops, a session's rows gone when it ends, and after the
station exits only its final table on the normal screen; a station
stopped by Ctrl-C says it no longer follows a session that goes on, not
that the session ended.
The bar stays on one line redrawn in place and leaves one final line.

Every wait is for something the panes show, polled a bounded number of
times; none is a fixed sleep.

  terminal_output_test.py SERVER SESSION REPLAY GROUND_STATION LOG_DIR
"""
import os
import re
import shlex
import subprocess
import sys
import tempfile
import time
import uuid

POLLS = 300  # of 50 ms: 15 s at most for one condition
MORE = re.compile(r"^\.\.\. and (\d+) more tracks$")
RANK = {"confirmed": 0, "dormant": 1, "tentative": 2}
STATUS = re.compile(r"^session (\S+): (?P<state>ended, last frame [0-9.]+ s ago|"
                    r"not followed( \(station stopped\))?(, last frame [0-9.]+ s ago)?|last frame [0-9.]+ s ago)"
                    r"(, (?P<count>\d+) tracks?)?(  STALE)?$")


def fail(message, screen=None):
    print("FAIL: " + message)
    if screen is not None:
        print("---- pane ----\n" + screen + "\n--------------")
    sys.exit(1)


class Tmux:
    """A tmux server of this test alone. A pane's program runs under sh,
    which then prints "exited N" and waits, so the pane stays (tmux's own
    remain-on-exit scrolls the pane to print its notice)."""

    def __init__(self, work):
        self.socket = "uavtrack-test-%d-%s" % (os.getpid(), uuid.uuid4().hex[:8])
        self.conf = os.path.join(work, "tmux.conf")
        with open(self.conf, "w") as f:
            f.write("set -g status off\nset -g history-limit 5000\n")

    def run(self, *args):
        done = subprocess.run(["tmux", "-L", self.socket, "-f", self.conf] + list(args),
                              capture_output=True, text=True)
        if done.returncode != 0:
            fail("tmux %s: %s" % (" ".join(args), done.stderr.strip()))
        return done.stdout

    def start(self, name, width, height, argv):
        program = " ".join(shlex.quote(a) for a in argv)
        self.run("new-session", "-d", "-s", name, "-x", str(width), "-y", str(height),
                 "%s; echo exited $?; exec sleep 600" % program)

    def capture(self, name, joined=False, history=False):
        args = ["capture-pane", "-p", "-t", name] + (["-J"] if joined else []) + (["-S", "-"] if history else [])
        lines = [line.rstrip() for line in self.run(*args).split("\n")]
        while lines and not lines[-1]:
            lines.pop()
        return lines

    def wait_for(self, name, condition, what):
        """The pane's lines once `condition` holds for the same screen twice
        in a row (a capture never falls inside a drawing then)."""
        for _ in range(POLLS):
            lines = self.capture(name)
            if condition(lines) and self.capture(name) == lines:
                return lines
            time.sleep(0.05)
        fail("%s never showed %s" % (name, what), "\n".join(self.capture(name)))

    def close(self):
        subprocess.run(["tmux", "-L", self.socket, "kill-server"], capture_output=True)
        # tmux leaves its socket file behind (tmux(1), -L: in TMUX_TMPDIR or /tmp).
        path = os.path.join(os.environ.get("TMUX_TMPDIR", "/tmp"), "tmux-%d" % os.getuid(), self.socket)
        if os.path.exists(path):
            os.unlink(path)


def check_fits(tmux, name, width, only=None, history=False):
    """No line reaches the width, and none wrapped: with wrapped lines
    joined (-J), a wrapped one would be longer than the width."""
    for joined in (False, True):
        lines = tmux.capture(name, joined=joined, history=history)
        for line in lines:
            if (only is None or only in line) and len(line) >= width:
                fail("%s: a line of %d characters in %d columns%s: %r" %
                     (name, len(line), width, " (joined)" if joined else "", line), "\n".join(lines))


def tokens(line):
    return [(m.group(0), m.start(), m.end()) for m in re.finditer(r"\S+", line)]


def table_parts(lines, screen):
    """(rows, status lines, messages) of a drawn table, its layout checked:
    the header first, the rows under it aligned with it, the status lines,
    then at most three messages and nothing else."""
    if not lines or not tokens(lines[0]) or tokens(lines[0])[0][0] not in ("session", "id"):
        fail("no header first", screen)
    header = tokens(lines[0])
    rows, i = [], 1
    while i < len(lines) and not STATUS.match(lines[i]) and not MORE.match(lines[i]):
        cells = tokens(lines[i])
        if len(cells) != len(header):
            fail("row %r has %d cells under %d headers" % (lines[i], len(cells), len(header)), screen)
        for (name, hb, he), (_, cb, ce) in zip(header, cells):
            # Text columns start under their header, numbers end under theirs.
            if (cb != hb) if name in ("session", "status") else (ce != he):
                fail("column %s of %r is not under its header" % (name, lines[i]), screen)
        rows.append(lines[i])
        i += 1
    # Too many tracks for the pane: the last row says how many were cut.
    more = 0
    if i < len(lines) and MORE.match(lines[i]):
        more = int(MORE.match(lines[i]).group(1))
        i += 1
    names = [name for name, _, _ in header]
    if "status" in names:
        ranks = [RANK.get(tokens(row)[names.index("status")][0], 9) for row in rows]
        if ranks != sorted(ranks):
            fail("rows not confirmed first, then dormant, then tentative", screen)
    status = []
    while i < len(lines) and STATUS.match(lines[i]):
        status.append(STATUS.match(lines[i]))
        i += 1
    messages = lines[i:]
    if not status or len(messages) > 3 or any(not m for m in messages):
        fail("status lines then at most 3 messages expected", screen)
    counted = sum(int(s.group("count")) for s in status if s.group("count"))
    if counted != len(rows) + more:
        fail("%d rows and %d cut for %d tracks in the status lines: a leftover or a missing row" %
             (len(rows), more, counted), screen)
    return rows, status, messages


def show(title, lines):
    print("== %s\n%s" % (title, "\n".join(lines)))


def command(argv):
    done = subprocess.run(argv, capture_output=True, text=True)
    if done.returncode != 0:
        fail("%s: exit %d: %s" % (" ".join(argv), done.returncode, done.stdout + done.stderr))
    return done.stdout


def check_width(tmux, bins, address, log, work, width):
    server_arg = "--server=" + address
    tickets, ids = [], []
    for name in ("a", "b"):
        tickets.append(os.path.join(work, "%s%d.ticket" % (name, width)))
        said = command([bins["session"], server_arg, "--create", tickets[-1]])
        ids.append(said.split()[2])
    station, replay = "station%d" % width, "replay%d" % width
    tmux.start(station, width, 40, [bins["station"], server_arg, "--ticket=" + ",".join(tickets), "--table=on"])
    tmux.wait_for(station, lambda l: all(any("subscribed to session " + i in x for x in l) for i in ids),
                  "both subscriptions")

    # The bar, mid-way: one line, redrawn in place.
    tmux.start(replay, width, 8, [bins["replay"], server_arg, "--ticket=" + tickets[0], "--log=" + log, "--speed=2"])
    bar = tmux.wait_for(replay, lambda l: any(re.search(r"\] [1-5]\d/60 scans", x) for x in l),
                        "the bar part-way")
    check_fits(tmux, replay, width, only="/60 scans")
    if sum("/60 scans" in x for x in bar) != 1:
        fail("the bar is on more than one line", "\n".join(bar))
    show("replay at %d columns, part-way" % width, bar)
    done = tmux.wait_for(replay, lambda l: any("replayed 60 scans" in x for x in l), "the replay's end")
    history = tmux.capture(replay, history=True)
    bars = [x for x in history if "/60 scans" in x]
    if len(bars) != 1 or not bars[0].endswith("done"):
        fail("one final bar line expected in the pane's history", "\n".join(history))
    check_fits(tmux, replay, width, only="/60 scans", history=True)
    show("replay at %d columns, ended" % width, done)

    # The feed of a stopped: STALE within a tick of 2 s.
    stale = tmux.wait_for(station, lambda l: any(ids[0].split("@")[0] in x and "STALE" in x for x in l), "STALE")
    check_fits(tmux, station, width)
    table_parts(stale, "\n".join(stale))
    show("station at %d columns, session a stopped" % width, stale)

    # b too, then a ends: its rows go, b's stay.
    command([bins["replay"], server_arg, "--ticket=" + tickets[1], "--log=" + log, "--speed=0"])
    both = tmux.wait_for(station, lambda l: sum(bool(STATUS.match(x)) for x in l) == 2, "both sessions")
    table_parts(both, "\n".join(both))
    command([bins["session"], server_arg, "--close", tickets[0]])
    ended = tmux.wait_for(station, lambda l: any(STATUS.match(x) and "ended" in x for x in l), "a's end")
    rows, status, _ = table_parts(ended, "\n".join(ended))
    local = ids[1].split("@")[0]
    cell = local if len(local) <= 7 else local[:6] + "~"  # the session column's cut
    if not rows or any(r.split()[0] != cell for r in rows):
        fail("rows of an ended session stay (b's rows are %s...)" % cell, "\n".join(ended))
    check_fits(tmux, station, width)
    show("station at %d columns, session a ended" % width, ended)

    # b ends: the station exits 0 and leaves its final table, nothing else.
    command([bins["session"], server_arg, "--close", tickets[1]])
    after = tmux.wait_for(station, lambda l: any(x.startswith("exited ") for x in l), "the station's exit")
    if "exited 0" not in after:
        fail("the station did not exit 0", "\n".join(after))
    final = tmux.capture(station, history=True)
    if final[-1] != "exited 0":
        fail("lines after the station's exit", "\n".join(final))
    final = final[:-1]
    rows, status, _ = table_parts(final, "\n".join(final))
    if rows or len(status) != 2 or not all(s.group("state").startswith("ended") for s in status):
        fail("the final table: both sessions ended, no rows", "\n".join(final))
    check_fits(tmux, station, width, history=True)
    show("station at %d columns, exited" % width, final)


def check_interrupt(tmux, bins, address, log, work, width):
    """Ctrl-C in the station's pane: its final table keeps the session's
    rows and says the station stopped following it, and the session is
    still open on the server."""
    server_arg = "--server=" + address
    ticket = os.path.join(work, "c%d.ticket" % width)
    session = command([bins["session"], server_arg, "--create", ticket]).split()[2]
    station = "interrupted%d" % width
    tmux.start(station, width, 40, [bins["station"], server_arg, "--ticket=" + ticket, "--table=on"])
    tmux.wait_for(station, lambda l: any("subscribed to session " + session in x for x in l), "the subscription")
    command([bins["replay"], server_arg, "--ticket=" + ticket, "--log=" + log, "--speed=0", "--keep_session"])
    tmux.wait_for(station, lambda l: any(STATUS.match(x) and STATUS.match(x).group("count") for x in l), "tracks")
    tmux.run("send-keys", "-t", station, "C-c")
    tmux.wait_for(station, lambda l: any(x.startswith("exited ") for x in l), "the station's exit")
    final = tmux.capture(station, history=True)
    if final[-1] != "exited 0":
        fail("the station did not exit 0 on Ctrl-C", "\n".join(final))
    final = final[:-1]
    rows, status, _ = table_parts(final, "\n".join(final))
    if len(status) != 1 or not status[0].group("state").startswith("not followed") or not rows:
        fail("the final table after Ctrl-C: the session not followed, its rows kept", "\n".join(final))
    check_fits(tmux, station, width, history=True)
    listed = command([bins["session"], server_arg, "--list"])
    if session.split("@")[0] not in listed:
        fail("the session did not outlive the station's Ctrl-C: " + listed)
    command([bins["session"], server_arg, "--close", ticket])
    show("station at %d columns, after Ctrl-C" % width, final)


def main(argv):
    if len(argv) != 6:
        fail(__doc__.strip().split("\n")[-1])
    bins = dict(zip(("server", "session", "replay", "station"), argv[1:5]))
    log = argv[5]
    with tempfile.TemporaryDirectory() as work:
        server = subprocess.Popen([bins["server"], "--address=127.0.0.1:0", "--shutdown_grace=1s"],
                                  stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        tmux = Tmux(work)
        try:
            line = server.stdout.readline()
            port = re.match(r"listening on port (\d+)", line)
            if not port:
                fail("the server said %r" % line)
            for width in (60, 80):
                check_width(tmux, bins, "127.0.0.1:" + port.group(1), log, work, width)
                check_interrupt(tmux, bins, "127.0.0.1:" + port.group(1), log, work, width)
        finally:
            tmux.close()
            server.terminate()
            server.wait()
    print("ok: table and bar at 60 and 80 columns, and the table after Ctrl-C")


if __name__ == "__main__":
    main(sys.argv)
