"""The exceptions of the client, one class per thing a caller may handle.

Every message names what is wrong: the ticket file, the TLS file, or the RPC,
the session and the server address with the gRPC status code and the
server's own explanation, e.g.

    SubscribeTracks of session s1-7e628660@127.0.0.1:50051 at 127.0.0.1:50051:
    PERMISSION_DENIED: session "s1-7e628660@127.0.0.1:50051": wrong or missing
    access token

The status codes and what the server means by each are those of
proto/uavtrack/v1/perception_service.proto (docs/service.md, "Status codes").
"""

from __future__ import annotations

import grpc


class UavtrackError(Exception):
    """Base class of every error this package raises."""


class TicketError(UavtrackError):
    """A ticket file that cannot be read, written or parsed; names the file."""

    def __init__(self, path: str, reason: str) -> None:
        super().__init__(f'ticket "{path}": {reason}')
        self.path = path
        self.reason = reason


class ConfigFileError(UavtrackError):
    """A detector or tracker config file that cannot be read or parsed."""

    def __init__(self, path: str, reason: str) -> None:
        super().__init__(f'config "{path}": {reason}')
        self.path = path
        self.reason = reason


class ConnectionConfigError(UavtrackError):
    """Connection options that cannot work: an empty address, half a client
    key pair, client files without a CA, an unreadable PEM file."""


class MalformedFrameError(UavtrackError):
    """A frame from the server that breaks the contract (a covariance that is
    not 6 x 6): a server of another version, not a usage error."""


class ServiceError(UavtrackError):
    """An RPC the server (or gRPC) refused.

    Attributes:
        rpc: the method, e.g. "GetStats".
        code: the gRPC status code.
        details: the status message, the server's reason.
        session_id: the session the call named, or None.
        address: the host:port the call went to.
    """

    def __init__(self, rpc: str, code: grpc.StatusCode, details: str, session_id: str | None, address: str) -> None:
        where = f" of session {session_id}" if session_id else ""
        super().__init__(f"{rpc}{where} at {address}: {code.name}: {details}")
        self.rpc = rpc
        self.code = code
        self.details = details
        self.session_id = session_id
        self.address = address


class SessionNotFoundError(ServiceError):
    """NOT_FOUND: no such session (never created, closed or expired)."""


class TokenRefusedError(ServiceError):
    """PERMISSION_DENIED: the ticket's access token is wrong for the session."""


class InvalidRequestError(ServiceError):
    """INVALID_ARGUMENT: a malformed config (an unknown preset, a field out of
    range) or scan; the details name the field."""


class ServerUnavailableError(ServiceError):
    """UNAVAILABLE: the server cannot be reached or is shutting down."""


_ERROR_CLASSES: dict[grpc.StatusCode, type[ServiceError]] = {
    grpc.StatusCode.NOT_FOUND: SessionNotFoundError,
    grpc.StatusCode.PERMISSION_DENIED: TokenRefusedError,
    grpc.StatusCode.INVALID_ARGUMENT: InvalidRequestError,
    grpc.StatusCode.UNAVAILABLE: ServerUnavailableError,
}


def service_error(rpc: str, code: grpc.StatusCode, details: str, session_id: str | None,
                  address: str) -> ServiceError:
    """The ServiceError subclass for `code` (ServiceError itself for codes
    without one)."""
    return _ERROR_CLASSES.get(code, ServiceError)(rpc, code, details, session_id, address)
