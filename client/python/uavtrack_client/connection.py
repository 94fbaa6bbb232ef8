"""Channels to uavtrack_server: plain on loopback, TLS or mutual TLS across a
network, as the C++ clients' --server / --tls_* flags (client/connection_flags.h,
lib/client/service_client.h's OpenChannel) make them.
"""

from __future__ import annotations

from dataclasses import dataclass

import grpc

from .errors import ConnectionConfigError
from .ticket import Ticket

DEFAULT_ADDRESS = "127.0.0.1:50051"

# The server pings idle connections every 20 s and allows a client ping every
# 10 s at most (docs/service.md, "Vanished clients"): the C++ clients' values.
_KEEPALIVE_OPTIONS = [("grpc.keepalive_time_ms", 20_000), ("grpc.keepalive_timeout_ms", 10_000)]


@dataclass(frozen=True)
class ConnectionOptions:
    """Where the server is and how to reach it.

    Attributes:
        address: host:port of uavtrack_server (--server).
        tls_ca: PEM file of the CA that signed the server's certificate:
            turns TLS on (--tls_ca).
        tls_cert, tls_key: PEM client certificate and its key, for a server
            that asks for mutual TLS; both or neither, and only with tls_ca.
        tls_server_name: the name the server's certificate carries, when it
            is not the host of the address dialled (e.g. an IP address).
    """

    address: str = DEFAULT_ADDRESS
    tls_ca: str | None = None
    tls_cert: str | None = None
    tls_key: str | None = None
    tls_server_name: str | None = None


@dataclass(frozen=True)
class _Credentials:
    root_certificates: bytes
    certificate_chain: bytes | None
    private_key: bytes | None


def _read_pem(path: str, flag: str) -> bytes:
    try:
        with open(path, "rb") as file:
            return file.read()
    except OSError as error:
        raise ConnectionConfigError(f'{flag}: cannot read "{path}": {error.strerror or error}') from error


def _credentials(options: ConnectionOptions) -> _Credentials | None:
    """The TLS files' contents, read once; None without TLS."""
    if bool(options.tls_cert) != bool(options.tls_key):
        raise ConnectionConfigError("tls_cert and tls_key go together (mutual TLS)")
    if not options.tls_ca:
        if options.tls_cert:
            raise ConnectionConfigError("tls_cert and tls_key need tls_ca")
        return None
    return _Credentials(
        root_certificates=_read_pem(options.tls_ca, "tls_ca"),
        certificate_chain=_read_pem(options.tls_cert, "tls_cert") if options.tls_cert else None,
        private_key=_read_pem(options.tls_key, "tls_key") if options.tls_key else None,
    )


class ChannelFactory:
    """Opens channels to any replica with one set of connection options.

    The TLS files are read and the options checked when it is made, so that a
    wrong file is an error at once, not at the first call. Channels connect
    lazily.

    Raises (constructor):
        ConnectionConfigError: naming the option or file.
    """

    def __init__(self, options: ConnectionOptions) -> None:
        if not options.address:
            raise ConnectionConfigError("server address: empty")
        self.options = options
        self._credentials = _credentials(options)

    def open(self, address: str) -> grpc.Channel:
        """A channel to `address` (host:port)."""
        channel_options = list(_KEEPALIVE_OPTIONS)
        if self._credentials is None:
            return grpc.insecure_channel(address, options=channel_options)
        if self.options.tls_server_name:
            channel_options.append(("grpc.ssl_target_name_override", self.options.tls_server_name))
        credentials = grpc.ssl_channel_credentials(
            root_certificates=self._credentials.root_certificates,
            private_key=self._credentials.private_key,
            certificate_chain=self._credentials.certificate_chain,
        )
        return grpc.secure_channel(address, credentials, options=channel_options)


def session_address(ticket: Ticket, fallback: str) -> str:
    """Where the calls naming the ticket's session go: the owner replica the
    ticket names, else `fallback` (the --server address).

    A server listening on all interfaces without --advertise_address names
    itself 0.0.0.0 or [::], which is no address to dial: the fallback then
    (client/connection_flags.cc, ConnectionFromFlags).
    """
    owner = ticket.owner_address
    if owner and not owner.startswith("0.0.0.0:") and not owner.startswith("[::]:"):
        return owner
    return fallback
