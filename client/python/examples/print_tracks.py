#!/usr/bin/python3
"""Prints a session's tracks, one line per track per frame, as frames arrive.

    print_tracks.py --ticket FILE [--server host:port] [--tls_ca CA [--tls_cert C --tls_key K]]

Needs PYTHONPATH=build/client/python:client/python (client/python/README.md).
"""

from __future__ import annotations

import argparse
import os
import sys

import uavtrack_client as uc

EPILOG = """\
Output (stdout): "subscribed to session ID" once no later frame can be missed,
then for every track of every frame one line

  t=<s.ns> track <id> <status> pos <x> <y> <z> m vel <vx> <vy> <vz> m/s

(position in G to the millimetre, velocity to the cm/s; status tentative,
confirmed or dormant), and "session ID ended: closed" (or "expired") at the end.
Frames lost because this program read too slowly are said on stderr.

Exit codes: 0 the session ended (closed or expired); 1 an error (a ticket that
cannot be read, a refused token, an unknown session, an unreachable server;
the reason on stderr); 2 bad arguments; 130 interrupted (Ctrl-C); 141 the
reader of stdout left (| head).
"""


def parse_arguments(argv: list[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        description="Subscribes to a uavtrack session's tracks and prints one line per track as frames arrive.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--ticket", required=True, metavar="FILE",
                        help="the session's ticket file (uavtrack_session --create writes one)")
    parser.add_argument("--server", default=uc.DEFAULT_ADDRESS, metavar="HOST:PORT",
                        help="uavtrack_server, when the ticket names no owner replica (default %(default)s)")
    parser.add_argument("--tls_ca", metavar="PEM", help="CA that signed the server's certificate: turns TLS on")
    parser.add_argument("--tls_cert", metavar="PEM", help="client certificate, for mutual TLS (with --tls_key)")
    parser.add_argument("--tls_key", metavar="PEM", help="private key of --tls_cert")
    parser.add_argument("--tls_server_name", metavar="NAME",
                        help="the name in the server's certificate, when it is not the host dialled")
    return parser.parse_args(argv)


def format_track(frame: uc.Frame, track: uc.Track) -> str:
    seconds, nanoseconds = divmod(frame.t_ns, 1_000_000_000)
    p, v = track.position, track.velocity
    return (f"t={seconds}.{nanoseconds:09d} track {track.track_id} {track.status} "
            f"pos {p.x:.3f} {p.y:.3f} {p.z:.3f} m vel {v.x:.2f} {v.y:.2f} {v.z:.2f} m/s")


def print_tracks(arguments: argparse.Namespace) -> None:
    ticket = uc.read_ticket(arguments.ticket)
    with uc.connect(arguments.server, tls_ca=arguments.tls_ca, tls_cert=arguments.tls_cert,
                    tls_key=arguments.tls_key, tls_server_name=arguments.tls_server_name) as client:
        with client.subscribe(ticket) as frames:
            print(f"subscribed to session {ticket.session_id}", flush=True)
            for frame in frames:
                if frame.dropped_before:
                    print(f"lost {frame.dropped_before} frames before t_ns {frame.t_ns} (reading too slowly)",
                          file=sys.stderr)
                for track in frame.tracks:
                    print(format_track(frame, track))
                sys.stdout.flush()
            print(f"session {ticket.session_id} ended: {frames.end_reason}", flush=True)


def main(argv: list[str]) -> int:
    arguments = parse_arguments(argv)
    try:
        print_tracks(arguments)
    except uc.UavtrackError as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130  # 128 + SIGINT, the shell's code; the `with` blocks closed the stream
    except BrokenPipeError:
        # Python's exit would flush stdout again and fail on it: stdout goes
        # to /dev/null first (the Python documentation, signal module, "Note
        # on SIGPIPE").
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141  # 128 + SIGPIPE, what a program the signal ends gives
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
