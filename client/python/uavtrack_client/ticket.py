"""The session ticket file the client programs pass between them.

One line "<session_id> <access_token>[ <owner_address>]\\n", fields separated
by spaces, readable by its owner only (mode 0600): the token is the key to
the session's tracks. A file of the first two fields (no owner) is read too.
The same format as lib/client/service_client.h's ReadTicket / WriteTicket
(docs/formats.md, "Session ticket").
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

from ._files import read_text
from .errors import TicketError

_EXPECTED_LINE = 'expected one line "<session_id> <access_token> [<owner_address>]"'


@dataclass(frozen=True)
class Ticket:
    """Who may use a session: what CreateSession returned.

    Attributes:
        session_id: "<local>@<owner host:port>".
        access_token: sent as "authorization: Bearer <token>"; left out of
            repr() so that it never reaches a log.
        owner_address: host:port of the replica that owns the session, where
            every call naming it goes; empty when unknown (a two-field file).
    """

    session_id: str
    access_token: str = field(repr=False)
    owner_address: str = ""


def read_ticket(path: str | os.PathLike[str]) -> Ticket:
    """Reads a ticket file.

    Raises:
        TicketError: naming the file, when it cannot be read or is not one
            line of two or three fields.
    """
    name = os.fspath(path)
    text = read_text(name, TicketError)
    fields = text.split()
    if len(fields) not in (2, 3) or text.strip().count("\n") != 0:
        raise TicketError(name, _EXPECTED_LINE)
    return Ticket(fields[0], fields[1], fields[2] if len(fields) == 3 else "")


def write_ticket(path: str | os.PathLike[str], ticket: Ticket) -> None:
    """Writes a ticket file with mode 0600 (also when it existed before).

    Without an owner the file keeps the two-field format.

    Raises:
        TicketError: naming the file, when it cannot be written.
    """
    name = os.fspath(path)
    line = f"{ticket.session_id} {ticket.access_token}"
    if ticket.owner_address:
        line += f" {ticket.owner_address}"
    try:
        descriptor = os.open(name, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        with os.fdopen(descriptor, "w", encoding="utf-8") as file:
            os.fchmod(file.fileno(), 0o600)
            file.write(line + "\n")
    except OSError as error:
        raise TicketError(name, f"cannot write: {error.strerror or error}") from error
