"""What the service sends, as frozen dataclasses: track frames, session
counters and session descriptions, converted from the wire messages of
proto/uavtrack/v1/perception_service.proto field by field. Positions and
velocities are in the global frame G (metres, m/s); times are ns.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from ._stubs import perception_service_pb2 as pb
from .errors import MalformedFrameError


class TrackStatus(enum.StrEnum):
    """A track's life-cycle state; the values are the names the track CSV
    (docs/formats.md, "Tracks CSV") and the ground station write."""

    UNSPECIFIED = "unspecified"
    TENTATIVE = "tentative"
    CONFIRMED = "confirmed"
    DORMANT = "dormant"


_STATUS_OF_WIRE = {
    pb.TRACK_STATUS_UNSPECIFIED: TrackStatus.UNSPECIFIED,
    pb.TRACK_STATUS_TENTATIVE: TrackStatus.TENTATIVE,
    pb.TRACK_STATUS_CONFIRMED: TrackStatus.CONFIRMED,
    pb.TRACK_STATUS_DORMANT: TrackStatus.DORMANT,
}


@dataclass(frozen=True, slots=True)
class Vector3:
    x: float
    y: float
    z: float

    @staticmethod
    def from_message(message: pb.Vector3) -> Vector3:
        return Vector3(message.x, message.y, message.z)


@dataclass(frozen=True, slots=True)
class Pose:
    """The sensor frame L in G: a point p_L lies at q * p_L + (x, y, z). The
    quaternion as it was sent with the scan, w first."""

    x: float
    y: float
    z: float
    qw: float
    qx: float
    qy: float
    qz: float

    @property
    def position(self) -> Vector3:
        return Vector3(self.x, self.y, self.z)

    @staticmethod
    def from_message(message: pb.Pose) -> Pose:
        return Pose(message.x, message.y, message.z, message.qw, message.qx, message.qy, message.qz)


@dataclass(frozen=True, slots=True)
class Detection:
    t_ns: int
    sensor_id: str
    position: Vector3
    point_count: int
    range: float  # from the sensor, m

    @staticmethod
    def from_message(message: pb.DetectionMessage) -> Detection:
        return Detection(message.t_ns, message.sensor_id, Vector3.from_message(message.position), message.point_count,
                         message.range)


Covariance = tuple[tuple[float, ...], ...]


@dataclass(frozen=True, slots=True)
class Track:
    """One live track after a scan.

    Attributes:
        covariance: the 6 x 6 covariance of [position; velocity] as six rows.
    """

    track_id: int
    status: TrackStatus
    position: Vector3
    velocity: Vector3
    covariance: Covariance

    @staticmethod
    def from_message(message: pb.TrackMessage) -> Track:
        values = tuple(message.covariance)
        if len(values) != 36:
            raise MalformedFrameError(f"track {message.track_id}: covariance has {len(values)} values, not 6 x 6 = 36")
        rows = tuple(values[i:i + 6] for i in range(0, 36, 6))
        status = _STATUS_OF_WIRE.get(message.status, TrackStatus.UNSPECIFIED)
        return Track(message.track_id, status, Vector3.from_message(message.position),
                     Vector3.from_message(message.velocity), rows)


@dataclass(frozen=True, slots=True)
class Frame:
    """What one processed scan gives.

    Attributes:
        sensor_pose: the scan's ego pose at t_ns (None if the server sent none).
        tracks: every live track (any status), by increasing track_id.
        dropped_before: frames this subscriber lost since its previous frame
            because it read too slowly (the server keeps 64 per subscriber).
    """

    t_ns: int
    sensor_id: str
    sensor_pose: Pose | None
    detections: tuple[Detection, ...]
    tracks: tuple[Track, ...]
    dropped_before: int

    @staticmethod
    def from_message(message: pb.TrackFrame) -> Frame:
        pose = Pose.from_message(message.sensor_pose) if message.HasField("sensor_pose") else None
        detections = tuple(Detection.from_message(d) for d in message.detections)
        tracks = tuple(Track.from_message(t) for t in message.tracks)
        return Frame(message.t_ns, message.sensor_id, pose, detections, tracks, message.dropped_before)


@dataclass(frozen=True, slots=True)
class SessionStats:
    """Counters since the session was created (SessionStatsMessage)."""

    scans: int
    points: int
    detections: int
    frames: int
    rejected_scans: int
    late_scans: int
    sensors: int
    live_tracks: int
    subscribers: int
    frames_dropped_for_subscribers: int
    processing_us_p50: float
    processing_us_p99: float
    detections_not_tracked: int
    restores: int
    scans_lost_in_restart: int

    @staticmethod
    def from_message(message: pb.SessionStatsMessage) -> SessionStats:
        return SessionStats(
            scans=message.scans, points=message.points, detections=message.detections, frames=message.frames,
            rejected_scans=message.rejected_scans, late_scans=message.late_scans, sensors=message.sensors,
            live_tracks=message.live_tracks, subscribers=message.subscribers,
            frames_dropped_for_subscribers=message.frames_dropped_for_subscribers,
            processing_us_p50=message.processing_us_p50, processing_us_p99=message.processing_us_p99,
            detections_not_tracked=message.detections_not_tracked, restores=message.restores,
            scans_lost_in_restart=message.scans_lost_in_restart)


@dataclass(frozen=True)
class SessionInfo:
    """A session as the server describes it.

    Attributes:
        config: the resolved SessionConfig message (detector and tracker
            settings, expected sensors, re-order window); a copy, yours.
        stats: its counters (GetSession); None from ListSessions, which
            gives ids and configs only.
    """

    session_id: str
    config: pb.SessionConfig
    stats: SessionStats | None

    @staticmethod
    def from_message(message: pb.SessionInfo, with_stats: bool) -> SessionInfo:
        config = pb.SessionConfig()
        config.CopyFrom(message.config)
        stats = SessionStats.from_message(message.stats) if with_stats else None
        return SessionInfo(message.session_id, config, stats)
