#!/usr/bin/python3
"""Checks what node-mavlink decoded from the ground station's --mavlink
(tests/client/mavlink_listener.cjs) against the station's tracks CSV, with
PROJ (Debian's python3-pyproj) for the geodesy: nothing of lib/geo or
lib/mavlink is used here.

  mavlink_csv_check.py --jsonl M.jsonl --csv TRACKS.csv --ticket TICKET
                       --origin LAT,LON,ALT --system_id N --component_id N

Every datagram one valid frame (checksums by node-mavlink's own CRC_EXTRA
table), one sequence counter without gaps, at least one HEARTBEAT of an
ADS-B component, and the ADSB_VEHICLE messages one to one, in order, the
confirmed rows of the CSV: the k-th message is the k-th confirmed row (so
the same track of the same frame), its ICAO address and callsign from the
session and track id as docs/mavlink.md defines them, latitude and longitude
the CSV's ENU position at --origin to the rounding of 1e-7 degree, height to
that of 1 mm, speeds and course over ground in the ENU frame at the track to
that of 1 cm/s and 0.01 degree. Prints what it checked; exit 1 on the first
mismatch.
"""
import argparse
import csv
import json
import math
import sys

import numpy
from pyproj import Transformer

ADSB_FLAGS = {"coords": 1, "altitude": 2, "heading": 4, "velocity": 8, "callsign": 16, "vertical_velocity": 128}
# A rounded value is within half a unit of the exact one; the slack is for
# the reference's own last bits (PROJ agrees with lib/geo to 1e-11 degree).
HALF_UNIT = 0.5 + 1e-3


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def fnv1a_32(text):
    h = 2166136261
    for byte in text.encode():
        h = ((h ^ byte) * 16777619) & 0xFFFFFFFF
    return h


def enu_to_ecef_rotation(lat_deg, lon_deg):
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    return numpy.array([
        [-math.sin(lon), -math.sin(lat) * math.cos(lon), math.cos(lat) * math.cos(lon)],
        [math.cos(lon), -math.sin(lat) * math.sin(lon), math.cos(lat) * math.sin(lon)],
        [0.0, math.cos(lat), math.sin(lat)],
    ])


def read_messages(path):
    records = [json.loads(line) for line in open(path)]
    if not records or "summary" not in records[-1]:
        fail(f"{path}: no summary line: the listener did not finish")
    return records[:-1], records[-1]["summary"]


def check_frames(messages, summary, args):
    if summary["invalid"] or summary["unknown"]:
        fail(f"node-mavlink refused packets: {summary}")
    if not summary["datagrams"] == summary["single_frames"] == summary["valid"] == len(messages):
        fail(f"datagrams, single frames, valid packets and messages differ: {summary}, {len(messages)} messages")
    for i, m in enumerate(messages):
        if m["magic"] != 0xFD or m["incompat_flags"] or (m["sysid"], m["compid"]) != (args.system_id, args.component_id):
            fail(f"message {i}: not an unsigned MAVLink 2 frame of {args.system_id}/{args.component_id}: {m}")
        if i and m["seq"] != (messages[i - 1]["seq"] + 1) % 256:
            fail(f"message {i}: sequence {m['seq']} after {messages[i - 1]['seq']}")
    heartbeats = [m["fields"] for m in messages if m["name"] == "HEARTBEAT"]
    expected = {"type": 27, "autopilot": 8, "base_mode": 0, "custom_mode": 0, "system_status": 4, "mavlink_version": 3}
    if not heartbeats:
        fail("no HEARTBEAT")
    for h in heartbeats:
        if h != expected:
            fail(f"HEARTBEAT {h}, expected {expected}")
    return len(heartbeats)


def expected_of(row, session, to_geodetic, rotation_at_origin):
    track_id = int(row["track_id"])
    lon, lat, h = to_geodetic.transform(float(row["x"]), float(row["y"]), float(row["z"]))
    velocity_enu = numpy.array([float(row["vx"]), float(row["vy"]), float(row["vz"])])
    east, north, up = enu_to_ecef_rotation(lat, lon).T @ (rotation_at_origin @ velocity_enu)
    return {
        "ICAO_address": ((fnv1a_32(session) >> 24) << 16) | (track_id & 0xFFFF),
        "callsign": f"UAV{track_id % 100000}",
        "lat": lat * 1e7, "lon": lon * 1e7, "altitude": h * 1e3,
        "hor_velocity": math.hypot(east, north) * 100, "ver_velocity": up * 100,
        "heading": math.degrees(math.atan2(east, north)) % 360 * 100,
    }


def check_vehicle(k, fields, want):
    for name in ("ICAO_address", "callsign"):
        if fields[name] != want[name]:
            fail(f"ADSB_VEHICLE {k}: {name} {fields[name]!r}, expected {want[name]!r}")
    for name in ("lat", "lon", "altitude", "hor_velocity", "ver_velocity"):
        if abs(fields[name] - want[name]) > HALF_UNIT:
            fail(f"ADSB_VEHICLE {k}: {name} {fields[name]}, expected {want[name]:.4f}")
    flags = sum(ADSB_FLAGS[f] for f in ("coords", "altitude", "velocity", "callsign", "vertical_velocity"))
    if fields["hor_velocity"] > 0:
        flags |= ADSB_FLAGS["heading"]
        course_error = (fields["heading"] - want["heading"] + 18000) % 36000 - 18000
        if abs(course_error) > HALF_UNIT:
            fail(f"ADSB_VEHICLE {k}: heading {fields['heading']}, expected {want['heading']:.4f}")
    fixed = {"flags": flags, "altitude_type": 1, "emitter_type": 14, "tslc": 0, "squawk": 0}
    for name, value in fixed.items():
        if fields[name] != value:
            fail(f"ADSB_VEHICLE {k}: {name} {fields[name]}, expected {value}")


def main():
    parser = argparse.ArgumentParser()
    for name in ("--jsonl", "--csv", "--ticket", "--origin"):
        parser.add_argument(name, required=True)
    parser.add_argument("--system_id", type=int, required=True)
    parser.add_argument("--component_id", type=int, required=True)
    args = parser.parse_args()
    session = open(args.ticket).read().split()[0]
    lat0, lon0, h0 = (float(v) for v in args.origin.split(","))
    to_geodetic = Transformer.from_pipeline(
        f"+proj=pipeline +step +inv +proj=topocentric +ellps=WGS84 +lat_0={lat0!r} +lon_0={lon0!r} +h_0={h0!r}"
        " +step +inv +proj=cart +ellps=WGS84 +step +proj=unitconvert +xy_in=rad +xy_out=deg")

    messages, summary = read_messages(args.jsonl)
    heartbeats = check_frames(messages, summary, args)
    vehicles = [m["fields"] for m in messages if m["name"] == "ADSB_VEHICLE"]
    rows = [r for r in csv.DictReader(open(args.csv)) if r["status"] == "confirmed"]
    if len(vehicles) != len(rows):
        fail(f"{len(vehicles)} ADSB_VEHICLE messages for {len(rows)} confirmed rows of {args.csv}")
    if not rows:
        fail(f"{args.csv}: no confirmed row: nothing was compared")
    for k, (fields, row) in enumerate(zip(vehicles, rows)):
        check_vehicle(k, fields, expected_of(row, session, to_geodetic, enu_to_ecef_rotation(lat0, lon0)))
    frames = len({r["t_ns"] for r in rows})
    tracks = len({r["track_id"] for r in rows})
    print(f"ok: {len(messages)} messages, {heartbeats} HEARTBEAT; {len(vehicles)} ADSB_VEHICLE = the {len(rows)} "
          f"confirmed rows ({tracks} tracks, {frames} frames)")


if __name__ == "__main__":
    main()
