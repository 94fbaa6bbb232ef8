"""A client of uavtrack_server's PerceptionService: sessions created, closed,
described and listed, their tracks subscribed to as an iterator of Frames.

The protocol is the C++ clients' (lib/client/service_client.h):
  - every call naming a session carries "authorization: Bearer <token>";
  - it goes to the replica owning the session: the ticket's owner address
    when it has one (unless 0.0.0.0 or [::]), else the server given; a
    replica answering FAILED_PRECONDITION with the trailing metadata
    "uavtrack-owner: host:port" is followed there at once, and that owner is
    remembered for the session's later calls;
  - a subscription is in once the initial metadata "uavtrack-subscribed"
    arrives: from then on it misses no frame, so subscribe() returns only then;
  - a subscription whose session was closed or expired ends with CANCELLED
    and the trailing metadata "uavtrack-session-ended": the iterator then
    simply stops. Any other end is an error.
The metadata keys are lib/wire/service_metadata.h's.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Iterable
from types import TracebackType
from typing import Self, TypeVar

import grpc

from ._stubs import perception_service_pb2 as pb
from ._stubs import perception_service_pb2_grpc as pb_grpc
from .config import session_config
from .connection import DEFAULT_ADDRESS, ChannelFactory, ConnectionOptions, session_address
from .errors import ServiceError, service_error
from .frames import Frame, SessionInfo, SessionStats
from .ticket import Ticket, read_ticket

AUTHORIZATION_KEY = "authorization"
BEARER_PREFIX = "Bearer "
SUBSCRIBED_KEY = "uavtrack-subscribed"
OWNER_KEY = "uavtrack-owner"
SESSION_ENDED_KEY = "uavtrack-session-ended"

# A session's id names its owner, which answers: one redirect is all a
# deployment needs; a second would mean replicas disagreeing, so stop there.
_MAX_REDIRECTS = 2

TicketLike = Ticket | str | os.PathLike[str]
Metadata = tuple[tuple[str, str], ...]
ResultT = TypeVar("ResultT")


def _metadata_value(metadata: Iterable[tuple[str, str]] | None, key: str) -> str | None:
    for item_key, value in metadata or ():
        if item_key == key:
            return value
    return None


def _as_ticket(ticket: TicketLike) -> Ticket:
    return ticket if isinstance(ticket, Ticket) else read_ticket(ticket)


def _error(rpc: str, error: grpc.RpcError, session_id: str | None, address: str) -> ServiceError:
    call: grpc.Call = error  # every RpcError the stubs raise is also the call
    return service_error(rpc, call.code(), call.details() or "", session_id, address)


class Subscription:
    """A SubscribeTracks stream: iterate it for Frames, in order.

    Iteration stops when the session ends (closed or expired: end_reason says
    which) or after close(). Use it in a `with` block so that the stream is
    closed however the block is left (an exception, KeyboardInterrupt).
    close() may be called from another thread to end a blocked iteration.

    Raises (while iterating):
        ServiceError: the stream ended for another reason (the server shut
            down: ServerUnavailableError; gRPC cut the call).
        MalformedFrameError: a frame breaking the contract (stream closed).
    """

    def __init__(self, call: grpc.Call, session_id: str, address: str) -> None:
        self._call = call
        self.session_id = session_id
        self.address = address
        #: "closed" or "expired" once the session's end ended the stream.
        self.end_reason: str | None = None
        self._closed_here = False
        self._finished = False

    def __iter__(self) -> Self:
        return self

    def __next__(self) -> Frame:
        if self._finished:
            raise StopIteration
        try:
            message = next(self._call)  # type: ignore[call-overload]
        except StopIteration:
            self._finished = True
            raise
        except grpc.RpcError as error:
            self._finished = True
            if self._closed_here:
                raise StopIteration from None
            ended: grpc.Call = error
            if ended.code() == grpc.StatusCode.CANCELLED:
                self.end_reason = _metadata_value(ended.trailing_metadata(), SESSION_ENDED_KEY)
                if self.end_reason is not None:
                    raise StopIteration from None
            raise _error("SubscribeTracks", error, self.session_id, self.address) from None
        try:
            return Frame.from_message(message)
        except Exception:
            self.close()
            raise

    def close(self) -> None:
        """Ends the stream (the server then drops the subscriber); idempotent."""
        if not self._finished:
            self._closed_here = True
            self._call.cancel()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 traceback: TracebackType | None) -> None:
        self.close()


class Client:
    """A connection to uavtrack_server, and to the replicas its sessions name.

    Calls take a Ticket or the path of a ticket file. Unary calls wait at most
    `timeout` seconds (None: no deadline). Close it (or use `with`) to close
    its channels.

    Raises (constructor):
        ConnectionConfigError: options that cannot work, naming the option
            or file.
    """

    def __init__(self, options: ConnectionOptions = ConnectionOptions(), *, timeout: float | None = 30.0) -> None:
        self._factory = ChannelFactory(options)
        self._timeout = timeout
        self._lock = threading.Lock()
        self._channels: dict[str, grpc.Channel] = {}
        self._owners: dict[str, str] = {}  # session id -> its owner, learnt from a redirect

    @property
    def server(self) -> str:
        """The address of the server asked when a ticket names no owner."""
        return self._factory.options.address

    def create_session(self, config: pb.SessionConfig | str | None = None) -> Ticket:
        """A new session on the server: a preset name, a SessionConfig
        (see config.session_config) or None for the server's defaults.

        Raises:
            InvalidRequestError: a bad config (an unknown preset, a field out
                of range), named by the server.
            ServiceError: any other refusal (RESOURCE_EXHAUSTED past
                max_sessions, ServerUnavailableError).
        """
        if isinstance(config, str):
            config = session_config(config)
        request = pb.CreateSessionRequest()
        if config is not None:
            request.config.CopyFrom(config)
        try:
            response = self._stub(self.server).CreateSession(request, timeout=self._timeout)
        except grpc.RpcError as error:
            raise _error("CreateSession", error, None, self.server) from None
        return Ticket(response.session_id, response.access_token, response.owner_address)

    def close_session(self, ticket: TicketLike) -> None:
        """Ends the session: its held scans are processed and published, then
        its subscribers' streams end."""
        self._session_call("CloseSession", ticket,
                           lambda stub, ref, md: stub.CloseSession(ref, metadata=md, timeout=self._timeout))

    def get_stats(self, ticket: TicketLike) -> SessionStats:
        """The session's counters since it was created."""
        message = self._session_call("GetStats", ticket,
                                     lambda stub, ref, md: stub.GetStats(ref, metadata=md, timeout=self._timeout))
        return SessionStats.from_message(message)

    def get_session(self, ticket: TicketLike) -> SessionInfo:
        """The session's resolved config and its counters."""
        message = self._session_call("GetSession", ticket,
                                     lambda stub, ref, md: stub.GetSession(ref, metadata=md, timeout=self._timeout))
        return SessionInfo.from_message(message, with_stats=True)

    def list_sessions(self) -> list[SessionInfo]:
        """Every session of the server asked (ids and configs, no stats;
        other replicas' sessions are not listed)."""
        try:
            response = self._stub(self.server).ListSessions(pb.ListSessionsRequest(), timeout=self._timeout)
        except grpc.RpcError as error:
            raise _error("ListSessions", error, None, self.server) from None
        return [SessionInfo.from_message(info, with_stats=False) for info in response.sessions]

    def subscribe(self, ticket: TicketLike) -> Subscription:
        """Subscribes to the session's frames; returns once the server has
        the subscriber in (no later frame is missed). A session that already
        has frames sends its latest first.

        Raises:
            TicketError: a ticket file that cannot be read.
            SessionNotFoundError, TokenRefusedError, ServiceError: refused.
        """
        def open_stream(stub: pb_grpc.PerceptionServiceStub, ref: pb.SessionRef, md: Metadata) -> grpc.Call:
            call = stub.SubscribeTracks(ref, metadata=md)
            if _metadata_value(call.initial_metadata(), SUBSCRIBED_KEY) is None:
                raise call  # refused before subscribing: its status says why
            return call

        loaded = _as_ticket(ticket)
        call = self._session_call("SubscribeTracks", loaded, open_stream)
        # Where the call went: the owner, learnt from a redirect if there was one.
        return Subscription(call, loaded.session_id, self._address_of(loaded.session_id, loaded))

    def close(self) -> None:
        """Closes every channel (open subscriptions end with them)."""
        with self._lock:
            channels, self._channels = list(self._channels.values()), {}
        for channel in channels:
            channel.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 traceback: TracebackType | None) -> None:
        self.close()

    def _stub(self, address: str) -> pb_grpc.PerceptionServiceStub:
        with self._lock:
            channel = self._channels.get(address)
            if channel is None:
                channel = self._channels[address] = self._factory.open(address)
        return pb_grpc.PerceptionServiceStub(channel)

    def _address_of(self, session_id: str, ticket: Ticket) -> str:
        with self._lock:
            owner = self._owners.get(session_id)
        return owner or session_address(ticket, self.server)

    def _session_call(self, rpc: str, ticket: TicketLike,
                      invoke: Callable[[pb_grpc.PerceptionServiceStub, pb.SessionRef, Metadata], ResultT]) -> ResultT:
        """invoke() at the session's owner with its token, following the
        owner a refusal names; a refusal as a ServiceError."""
        loaded = _as_ticket(ticket)
        ref = pb.SessionRef(session_id=loaded.session_id)
        metadata: Metadata = ((AUTHORIZATION_KEY, BEARER_PREFIX + loaded.access_token),)
        address = self._address_of(loaded.session_id, loaded)
        for redirects in range(_MAX_REDIRECTS + 1):
            try:
                return invoke(self._stub(address), ref, metadata)
            except grpc.RpcError as error:
                refused: grpc.Call = error
                owner = None
                if refused.code() == grpc.StatusCode.FAILED_PRECONDITION:
                    owner = _metadata_value(refused.trailing_metadata(), OWNER_KEY)
                if not owner or owner == address or redirects == _MAX_REDIRECTS:
                    raise _error(rpc, error, loaded.session_id, address) from None
                with self._lock:
                    self._owners[loaded.session_id] = owner
                address = owner
        raise AssertionError("unreachable: the last attempt returns or raises")


def connect(server: str = DEFAULT_ADDRESS, *, tls_ca: str | None = None, tls_cert: str | None = None,
            tls_key: str | None = None, tls_server_name: str | None = None, timeout: float | None = 30.0) -> Client:
    """A Client of the server at `server` (host:port), with the C++ clients'
    connection flags: tls_ca turns TLS on; tls_cert and tls_key add a client
    certificate (mutual TLS); tls_server_name is the name the server's
    certificate carries when it is not the host dialled.

    Raises:
        ConnectionConfigError: naming the option or the unreadable file.
    """
    options = ConnectionOptions(server, tls_ca, tls_cert, tls_key, tls_server_name)
    return Client(options, timeout=timeout)
