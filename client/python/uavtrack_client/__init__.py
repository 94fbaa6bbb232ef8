"""uavtrack_client: a Python client of uavtrack_server's perception service.

    import uavtrack_client as uc

    with uc.connect("127.0.0.1:50051") as client:
        ticket = client.create_session("S1")
        uc.write_ticket("ticket", ticket)          # for uavtrack_replay --ticket
        with client.subscribe(ticket) as frames:
            for frame in frames:                    # ends when the session closes
                for track in frame.tracks:
                    print(frame.t_ns, track.track_id, track.status, track.position)

Needs the stubs generated at build time (build/client/python) on PYTHONPATH
beside client/python: client/python/README.md.
"""

from .client import Client, Subscription, connect
from .config import read_config_file, session_config
from .connection import DEFAULT_ADDRESS, ConnectionOptions
from .errors import (ConfigFileError, ConnectionConfigError, InvalidRequestError, MalformedFrameError,
                     ServerUnavailableError, ServiceError, SessionNotFoundError, TicketError, TokenRefusedError,
                     UavtrackError)
from .frames import Detection, Frame, Pose, SessionInfo, SessionStats, Track, TrackStatus, Vector3
from .ticket import Ticket, read_ticket, write_ticket

__all__ = [
    "Client", "ConfigFileError", "ConnectionConfigError", "ConnectionOptions", "DEFAULT_ADDRESS", "Detection", "Frame",
    "InvalidRequestError", "MalformedFrameError", "Pose", "ServerUnavailableError", "ServiceError", "SessionInfo",
    "SessionNotFoundError", "SessionStats", "Subscription", "Ticket", "TicketError", "TokenRefusedError", "Track",
    "TrackStatus", "UavtrackError", "Vector3", "connect", "read_config_file", "read_ticket", "session_config",
    "write_ticket",
]
