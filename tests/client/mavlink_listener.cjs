// The MAVLink oracle of the ground station's --mavlink test: node-mavlink
// (pinned in tests/fixtures/package.json) decodes everything that arrives on
// a UDP port of the loopback, with its own parser and its own CRC_EXTRA
// table, and writes one JSON object a message.
//   . tests/fixtures/npm_env.sh && node tests/client/mavlink_listener.cjs OUT.jsonl
// Prints "listening on port N" once bound (an ephemeral port), "heartbeat"
// when the first HEARTBEAT has been decoded, and ends when the datagram
// "uavtrack: end" comes, after a last line {"summary": ...}: datagrams
// received, frames whose length is that of one unsigned MAVLink 2 frame,
// and node-mavlink's counts of valid, invalid (checksum) and unknown packets.
'use strict';

const dgram = require('node:dgram');
const fs = require('node:fs');
const { MavLinkPacketSplitter, MavLinkPacketParser, minimal, common } = require('node-mavlink');

const END = 'uavtrack: end';
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };

function jsonValue(value) {
  return typeof value === 'bigint' ? value.toString() : value;
}

// The message's fields under their names in the XML definition.
function fieldsOf(packet) {
  const clazz = REGISTRY[packet.header.msgid];
  if (!clazz) return { name: null, fields: {} };
  const data = packet.protocol.data(packet.payload, clazz);
  const fields = {};
  for (const field of clazz.FIELDS) fields[field.source] = jsonValue(data[field.name]);
  return { name: clazz.MSG_NAME, fields };
}

function main() {
  if (process.argv.length !== 3) {
    console.error('usage: mavlink_listener.cjs OUT.jsonl');
    process.exit(2);
  }
  const out = fs.createWriteStream(process.argv[2]);
  const splitter = new MavLinkPacketSplitter();
  const parser = splitter.pipe(new MavLinkPacketParser());
  let datagrams = 0;
  let singleFrames = 0;
  let heardHeartbeat = false;
  parser.on('data', (packet) => {
    const { name, fields } = fieldsOf(packet);
    const h = packet.header;
    out.write(JSON.stringify({
      name, msgid: h.msgid, magic: h.magic, seq: h.seq, sysid: h.sysid, compid: h.compid,
      payload_length: h.payloadLength, incompat_flags: h.incompatibilityFlags, compat_flags: h.compatibilityFlags,
      crc: packet.crc, fields,
    }) + '\n');
    if (name === 'HEARTBEAT' && !heardHeartbeat) {
      heardHeartbeat = true;
      console.log('heartbeat');
    }
  });
  parser.on('end', () => {
    const summary = {
      datagrams, single_frames: singleFrames, valid: splitter.validPackages, invalid: splitter.invalidPackages,
      unknown: splitter.unknownPackagesCount,
    };
    out.end(JSON.stringify({ summary }) + '\n', () => process.exit(0));
  });

  const socket = dgram.createSocket('udp4');
  socket.on('message', (datagram) => {
    if (datagram.toString() === END) {
      socket.close();
      splitter.end();
      return;
    }
    ++datagrams;
    // An unsigned MAVLink 2 frame: STX, len, 8 more header bytes, the
    // payload, 2 checksum bytes, and nothing else in the datagram.
    if (datagram.length >= 12 && datagram[0] === 0xfd && datagram[2] === 0 &&
        datagram.length === 12 + datagram[1]) {
      ++singleFrames;
    }
    splitter.write(datagram);
  });
  socket.bind(0, '127.0.0.1', () => console.log(`listening on port ${socket.address().port}`));
}

main();
