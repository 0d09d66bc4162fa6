// Independent check of a jointflow recording with the reference MCAP library for TypeScript
// (@mcap/core) and protobufjs. Nothing here shares code with the C++ writer.
//
// usage: node check_recording.cjs DEPS_DIR FILE.mcap EXPECTED.json
//   DEPS_DIR: the folder where run_js_test.sh installed the npm packages.
// Checks: the stream reader parses every record and validates every chunk CRC; the indexed reader
// loads the summary (validating the summary CRC) and reads every message through the chunk and
// message indexes; the DataEnd CRC matches a CRC-32 of the data section computed here; the
// schemas are FileDescriptorSets from which protobufjs decodes each message to exactly the values
// the writer reported; header metadata (writer, host, domain, QoS, units, config) is present.
"use strict";
const path = require("node:path");
const fs = require("node:fs");
const { createRequire } = require("node:module");

const [depsDir, file, expectedFile] = process.argv.slice(2);
if (!expectedFile) {
  console.error("usage: node check_recording.cjs DEPS_DIR FILE.mcap EXPECTED.json");
  process.exit(2);
}
const req = createRequire(path.join(path.resolve(depsDir), "package.json"));
const { McapStreamReader, McapIndexedReader } = req("@mcap/core");
const { crc32 } = req("@foxglove/crc");
const protobuf = req("protobufjs");
const descriptor = req("protobufjs/ext/descriptor");

let failures = 0;
function check(cond, what) {
  if (!cond) {
    failures++;
    console.error("FAIL: " + what);
  }
}

const bytes = new Uint8Array(fs.readFileSync(file));
const expected = JSON.parse(fs.readFileSync(expectedFile, "utf8")).messages;

// Values as the writer reported them: 64-bit integers as decimal strings, doubles as numbers
// (compared with Object.is so that -0 and 0 differ).
function sameValue(got, want) {
  if (Array.isArray(want)) {
    return Array.isArray(got) && got.length === want.length && want.every((w, i) => sameValue(got[i], w));
  }
  if (typeof want === "string" && typeof got !== "string") return String(got) === want;
  return Object.is(got, want);
}

function decoderFor(schema, cache) {
  if (cache.has(schema.id)) return cache.get(schema.id);
  check(schema.encoding === "protobuf", `schema ${schema.name}: encoding ${schema.encoding}`);
  const set = descriptor.FileDescriptorSet.decode(schema.data);
  const root = protobuf.Root.fromDescriptor(set);
  const type = root.lookupType(schema.name);
  cache.set(schema.id, type);
  return type;
}

function compareMessages(label, messages, channelsById, schemasById) {
  check(messages.length === expected.length, `${label}: ${messages.length} messages, expected ${expected.length}`);
  const decoders = new Map();
  let bad = 0;
  messages.forEach((m, i) => {
    const e = expected[i];
    if (!e) return;
    const ch = channelsById.get(m.channelId);
    const type = decoderFor(schemasById.get(ch.schemaId), decoders);
    const obj = type.toObject(type.decode(m.data), { longs: String, defaults: false, arrays: true });
    const problems = [];
    if (ch.topic !== e.topic) problems.push(`topic ${ch.topic}`);
    if (ch.messageEncoding !== "protobuf") problems.push(`encoding ${ch.messageEncoding}`);
    if (m.sequence !== e.sequence) problems.push(`sequence ${m.sequence}`);
    if (String(m.logTime) !== e.logTime) problems.push(`logTime ${m.logTime}`);
    if (String(m.publishTime) !== e.publishTime) problems.push(`publishTime ${m.publishTime}`);
    for (const [k, want] of Object.entries(e.fields)) {
      const camel = k.replace(/_([a-z])/g, (_, c) => c.toUpperCase());
      const got = k in obj ? obj[k] : obj[camel];
      if (!sameValue(got, want)) problems.push(`${k}: got ${JSON.stringify(got)} want ${JSON.stringify(want)}`);
    }
    if (problems.length && bad++ < 5) check(false, `${label}: message ${i}: ${problems.join("; ")}`);
  });
  check(bad === 0, `${label}: ${bad} messages differ`);
}

async function main() {
  // 1. Streaming: every record in file order, chunk CRCs validated.
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(bytes);
  const streamed = [];
  const streamChannels = new Map();
  const streamSchemas = new Map();
  let header;
  let dataEnd;
  for (let r; (r = stream.nextRecord()); ) {
    if (r.type === "Header") header = r;
    else if (r.type === "Schema") streamSchemas.set(r.id, r);
    else if (r.type === "Channel") streamChannels.set(r.id, r);
    else if (r.type === "Message") streamed.push(r);
    else if (r.type === "DataEnd" && !dataEnd) dataEnd = r;
  }
  check(stream.done(), "stream reader did not reach the footer and trailing magic");
  check(header && header.profile === "x-jointflow", `header profile ${header && header.profile}`);
  check(header && header.library.startsWith("jointflow-record "), `header library ${header && header.library}`);
  compareMessages("stream reader", streamed, streamChannels, streamSchemas);

  // 2. Indexed: summary (its CRC validated on load), chunk and message indexes, statistics.
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  check(reader.footer.summaryCrc !== 0, "summary CRC is 0 (not written)");
  const indexed = [];
  for await (const m of reader.readMessages({ validateCrcs: true })) indexed.push(m);
  compareMessages("indexed reader", indexed, reader.channelsById, reader.schemasById);
  const stats = reader.statistics;
  check(stats && stats.messageCount === BigInt(expected.length), `statistics messageCount ${stats && stats.messageCount}`);
  check(stats && stats.chunkCount === reader.chunkIndexes.length, "statistics chunkCount vs chunk indexes");
  check(reader.chunkIndexes.length > 5, `only ${reader.chunkIndexes.length} chunks`);

  // 3. The data section CRC, recomputed here over [0, DataEnd).
  const dataCrc = crc32(bytes.subarray(0, Number(reader.dataEndOffset)));
  check(reader.dataSectionCrc !== undefined && reader.dataSectionCrc === dataCrc,
        `data section CRC ${reader.dataSectionCrc} vs computed ${dataCrc}`);
  check(dataEnd && dataEnd.dataSectionCrc === dataCrc, "stream DataEnd CRC");

  // 4. Header metadata and channel metadata.
  const meta = new Map();
  for await (const md of reader.readMetadata()) meta.set(md.name, md.metadata);
  const rec = meta.get("jointflow.recorder");
  check(rec && rec.get("writer") && rec.get("host") && rec.get("dds_domain") === "42", "jointflow.recorder metadata");
  check(meta.has("jointflow.units") && meta.get("jointflow.units").get("jointflow/imu").includes("rad/s"), "units metadata");
  check(meta.has("jointflow.qos") && meta.get("jointflow.qos").get("jointflow/imu qos.reliability") === "RELIABLE",
        "QoS metadata");
  check(meta.has("jointflow.config") && meta.get("jointflow.config").get("text").includes("knee"), "config metadata");
  const imuChannel = [...reader.channelsById.values()].find((c) => c.topic === "jointflow/imu");
  check(imuChannel && imuChannel.metadata.get("units").includes("m/s^2"), "channel units metadata");
  check(imuChannel && imuChannel.metadata.get("qos.history") === "KEEP_LAST 2000", "channel QoS metadata");

  if (failures) {
    console.error(`${failures} check(s) failed`);
    process.exit(1);
  }
  console.log(`OK: ${file}: ${indexed.length} messages in ${reader.chunkIndexes.length} chunks; ` +
              "chunk, data section and summary CRCs valid; every message decoded bit for bit");
}

main().catch((e) => {
  console.error("FAIL: " + (e && e.stack ? e.stack : e));
  process.exit(1);
});
