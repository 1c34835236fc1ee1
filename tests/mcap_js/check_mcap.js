#!/usr/bin/env node
// Reads an MCAP file with @mcap/core's indexed reader, an implementation
// independent of farsight::mcap, and checks it against expectations:
//   node check_mcap.js FILE.mcap EXPECT.json
// EXPECT.json: {"profile", "messageCount",
//   "channels": [{"topic", "schemaName", "schemaEncoding", "messageEncoding", "count"}],
//   "payloads": [{"topic", "index", "hex"}],             // index-th message on topic, log-time order
//   "windows":  [{"topic", "startTime", "endTime", "count"}]}  // times in ns, as strings
// Prints one line per check; exits 0 when all pass, 1 otherwise.
"use strict";

const fs = require("node:fs");
const { McapIndexedReader } = require("@mcap/core");
const zstd = require("@foxglove/wasm-zstd");

class FileReadable {
  constructor(fd) {
    this.fd = fd;
  }
  async size() {
    return BigInt(fs.fstatSync(this.fd).size);
  }
  async read(offset, size) {
    const buf = Buffer.alloc(Number(size));
    const n = fs.readSync(this.fd, buf, 0, Number(size), Number(offset));
    if (n !== Number(size)) throw new Error(`short read at ${offset}: ${n} of ${size} bytes`);
    return buf;
  }
}

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures++;
}

async function main() {
  const [file, expectPath] = process.argv.slice(2);
  if (!file || !expectPath) {
    console.error("usage: check_mcap.js FILE.mcap EXPECT.json");
    process.exit(2);
  }
  const expect = JSON.parse(fs.readFileSync(expectPath, "utf8"));
  await zstd.isLoaded;
  const fd = fs.openSync(file, "r");
  const reader = await McapIndexedReader.Initialize({
    readable: new FileReadable(fd),
    decompressHandlers: { zstd: (data, size) => zstd.decompress(data, Number(size)) },
  });

  check(reader.header.profile === expect.profile, `profile ${JSON.stringify(reader.header.profile)}`);
  check(reader.chunkIndexes.length > 1, `${reader.chunkIndexes.length} chunk indexes`);
  const stats = reader.statistics;
  check(stats !== undefined && stats.messageCount === BigInt(expect.messageCount),
        `statistics message count ${stats && stats.messageCount}`);

  const byTopic = new Map();
  for (const ch of reader.channelsById.values()) byTopic.set(ch.topic, ch);
  check(byTopic.size === expect.channels.length, `${byTopic.size} channels`);
  for (const want of expect.channels) {
    const ch = byTopic.get(want.topic);
    const schema = ch && reader.schemasById.get(ch.schemaId);
    check(ch !== undefined && ch.messageEncoding === want.messageEncoding,
          `channel ${want.topic} encoding ${ch && ch.messageEncoding}`);
    check(schema !== undefined && schema.name === want.schemaName && schema.encoding === want.schemaEncoding,
          `channel ${want.topic} schema ${schema && schema.name} (${schema && schema.encoding})`);
    const counted = ch && stats && stats.channelMessageCounts.get(ch.id);
    check(counted === BigInt(want.count), `channel ${want.topic} statistics count ${counted}`);
  }

  // Every message, CRCs checked, in log-time order.
  const seen = new Map();
  let total = 0;
  let lastTime = -1n;
  let ordered = true;
  for await (const msg of reader.readMessages({ validateCrcs: true })) {
    const topic = reader.channelsById.get(msg.channelId).topic;
    if (!seen.has(topic)) seen.set(topic, []);
    seen.get(topic).push(msg);
    if (msg.logTime < lastTime) ordered = false;
    lastTime = msg.logTime;
    total++;
  }
  check(total === expect.messageCount, `read ${total} messages`);
  check(ordered, "messages in log-time order");
  for (const want of expect.channels) {
    const n = (seen.get(want.topic) || []).length;
    check(n === want.count, `read ${n} messages on ${want.topic}`);
  }
  for (const p of expect.payloads) {
    const msg = (seen.get(p.topic) || [])[p.index];
    const hex = msg ? Buffer.from(msg.data).toString("hex") : "<missing>";
    check(hex === p.hex, `payload ${p.topic}[${p.index}] ${hex.slice(0, 16)}...`);
  }

  // Indexed seeks by topic and time window.
  for (const w of expect.windows) {
    let n = 0;
    for await (const msg of reader.readMessages({
      topics: [w.topic], startTime: BigInt(w.startTime), endTime: BigInt(w.endTime), validateCrcs: true,
    })) {
      if (msg.logTime < BigInt(w.startTime) || msg.logTime > BigInt(w.endTime)) n = -1e9;
      n++;
    }
    check(n === w.count, `window ${w.topic} [${w.startTime}, ${w.endTime}]: ${n} messages`);
  }
  fs.closeSync(fd);
  console.log(failures === 0 ? "all checks passed" : `${failures} checks failed`);
  process.exit(failures === 0 ? 0 : 1);
}

main().catch((err) => {
  console.error(`FAIL ${err && err.stack ? err.stack : err}`);
  process.exit(1);
});
