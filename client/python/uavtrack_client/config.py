"""The config of a session to create, as the C++ clients' --preset,
--detector_config, --tracker_config and --expected_sensors flags build it
(client/session_config_flags.h, SessionConfigFromFlags).

Config files are protobuf text format or JSON, told apart as
lib/config/proto_file.h does: JSON when the name ends in ".json" or the text
starts with "{" (docs/formats.md, "Configuration files"). Presets are
resolved by the server (a DetectorConfig naming one starts from it), which
refuses an unknown name with INVALID_ARGUMENT listing the known ones.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import TypeVar

from google.protobuf import json_format, text_format
from google.protobuf.message import Message

from ._files import read_text
from ._stubs import detector_config_pb2, perception_service_pb2, tracker_config_pb2
from .errors import ConfigFileError

MessageT = TypeVar("MessageT", bound=Message)


def read_config_file(path: str | os.PathLike[str], message: MessageT) -> MessageT:
    """Parses a protobuf text or JSON file into `message` (cleared first) and
    returns it. Unknown fields are errors.

    Raises:
        ConfigFileError: naming the file, with the parser's reason.
    """
    name = os.fspath(path)
    text = read_text(name, ConfigFileError)
    message.Clear()
    try:
        if name.endswith(".json") or text.lstrip().startswith("{"):
            json_format.Parse(text, message)
        else:
            text_format.Parse(text, message)
    except (json_format.ParseError, text_format.ParseError) as error:
        raise ConfigFileError(name, str(error)) from error
    return message


def session_config(preset: str | None = None, *, detector_config: str | os.PathLike[str] | None = None,
                   tracker_config: str | os.PathLike[str] | None = None, expected_sensors: Sequence[str] = (),
                   reorder_window_ns: int | None = None) -> perception_service_pb2.SessionConfig:
    """A SessionConfig message.

    Args:
        preset: the detector preset (e.g. "SM", "S1"); ignored with
            detector_config. Neither: the server's default preset (SM).
        detector_config: a DetectorConfig file (text or JSON).
        tracker_config: a TrackerConfig file. None: the defaults.
        expected_sensors: sensor ids the session waits for from its first
            scan (several observers).
        reorder_window_ns: how long a scan may wait for a slower sensor's
            scans, in [0, 5e9]. None: the server's 200 ms.

    Raises:
        ConfigFileError: a file that cannot be read or parsed.
    """
    config = perception_service_pb2.SessionConfig()
    if detector_config is not None:
        config.detector.CopyFrom(read_config_file(detector_config, detector_config_pb2.DetectorConfig()))
    elif preset is not None:
        config.detector.preset = preset
    if tracker_config is not None:
        config.tracker.CopyFrom(read_config_file(tracker_config, tracker_config_pb2.TrackerConfig()))
    config.expected_sensors.extend(expected_sensors)
    if reorder_window_ns is not None:
        config.reorder_window_ns = reorder_window_ns
    return config
