// The independent side of the MAVLink interop test (tests/mavlink/node_interop_test.cc), written
// against node-mavlink (pinned in package.json, installed by scripts/setup.sh).
//   node mavlink_peer.js decode   stdin: hex bytes, one chunk a line; stdout: one JSON object per
//                                 frame node-mavlink accepted ({name, msgid, sysid, compid, seq,
//                                 fields: {common.xml field name: value}})
//   node mavlink_peer.js encode   stdin: JSON lines {name, sysid, compid, seq, fields}; stdout:
//                                 the frame node-mavlink serializes for each, as hex
'use strict';
const { PassThrough } = require('stream');
const readline = require('readline');
const mavlink = require('node-mavlink');

const REGISTRY = { ...mavlink.minimal.REGISTRY, ...mavlink.common.REGISTRY };
const BY_NAME = {};
for (const clazz of Object.values(REGISTRY)) BY_NAME[clazz.MSG_NAME] = clazz;

function plain(value) {
  if (typeof value === 'bigint') return value.toString();
  if (Array.isArray(value)) return value.map(plain);
  return value;
}

function readLines() {
  return new Promise((resolve) => {
    const lines = [];
    const rl = readline.createInterface({ input: process.stdin });
    rl.on('line', (line) => { if (line.trim()) lines.push(line.trim()); });
    rl.on('close', () => resolve(lines));
  });
}

async function decode() {
  const lines = await readLines();
  const input = new PassThrough();
  const reader = input.pipe(new mavlink.MavLinkPacketSplitter()).pipe(new mavlink.MavLinkPacketParser());
  const done = new Promise((resolve) => reader.on('end', resolve));
  reader.on('data', (packet) => {
    const clazz = REGISTRY[packet.header.msgid];
    if (!clazz) {
      console.log(JSON.stringify({ name: null, msgid: packet.header.msgid }));
      return;
    }
    const data = packet.protocol.data(packet.payload, clazz);
    const fields = {};
    for (const f of clazz.FIELDS) fields[f.source] = plain(data[f.name]);
    console.log(JSON.stringify({
      name: clazz.MSG_NAME, msgid: packet.header.msgid, sysid: packet.header.sysid,
      compid: packet.header.compid, seq: packet.header.seq,
      payload_length: packet.header.payloadLength, fields,
    }));
  });
  for (const line of lines) input.write(Buffer.from(line, 'hex'));
  input.end();
  await done;
}

async function encode() {
  for (const line of await readLines()) {
    const spec = JSON.parse(line);
    const clazz = BY_NAME[spec.name];
    if (!clazz) throw new Error(`node-mavlink has no message ${spec.name}`);
    const message = new clazz();
    for (const f of clazz.FIELDS) {
      if (!(f.source in spec.fields)) continue;
      const value = spec.fields[f.source];
      message[f.name] = f.type.startsWith('uint64_t') || f.type.startsWith('int64_t') ? BigInt(value) : value;
    }
    const protocol = new mavlink.MavLinkProtocolV2(spec.sysid, spec.compid);
    console.log(protocol.serialize(message, spec.seq).toString('hex'));
  }
}

const mode = process.argv[2];
(mode === 'decode' ? decode() : mode === 'encode' ? encode() : Promise.reject(new Error('usage: decode|encode')))
  .catch((error) => { console.error(error.message); process.exit(1); });
