// Rewrites a jointflow recording with another MCAP writer, the reference TypeScript library's
// McapWriter (@mcap/core), so the project's reader is tested on files it did not write itself.
// The copy carries every Schema, Channel, Message and Metadata record of the source, plus what
// our writer never produces and a reader must skip (MCAP specification): an Attachment, an
// extra Metadata record and, in the unchunked variant, records with private opcodes (0x80-0xFF)
// between the messages. Channel and schema ids are renumbered by the writer on purpose.
//
// usage: node write_foreign_recording.cjs DEPS_DIR SOURCE.mcap OUT_CHUNKED.mcap OUT_PLAIN.mcap
"use strict";
const path = require("node:path");
const fs = require("node:fs");
const { createRequire } = require("node:module");

const [depsDir, source, outChunked, outPlain] = process.argv.slice(2);
if (!outPlain) {
  console.error("usage: node write_foreign_recording.cjs DEPS_DIR SOURCE.mcap OUT_CHUNKED.mcap OUT_PLAIN.mcap");
  process.exit(2);
}
const req = createRequire(path.join(path.resolve(depsDir), "package.json"));
const { McapStreamReader, McapWriter } = req("@mcap/core");
const { crc32 } = req("@foxglove/crc");

// Every data-section record of the source, in file order (summary repeats are dropped).
function readRecords(file) {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(new Uint8Array(fs.readFileSync(file)));
  const out = [];
  let inSummary = false;
  for (let rec; (rec = reader.nextRecord()); ) {
    if (rec.type === "DataEnd") inSummary = true;
    if (!inSummary && ["Header", "Schema", "Channel", "Message", "Metadata"].includes(rec.type)) out.push(rec);
  }
  if (!reader.done()) throw new Error(`${file}: the stream reader did not reach the end`);
  return out;
}

// A file sink that can also splice raw bytes between the writer's records.
class FileSink {
  constructor(file) {
    this.fd = fs.openSync(file, "w");
    this.pos = 0n;
  }
  async write(buffer) {
    fs.writeSync(this.fd, buffer);
    this.pos += BigInt(buffer.byteLength);
  }
  position() {
    return this.pos;
  }
  close() {
    fs.closeSync(this.fd);
  }
}

// A record with a private opcode: opcode byte, uint64 LE length, content.
function privateRecord(opcode, content) {
  const buf = new Uint8Array(9 + content.length);
  const view = new DataView(buf.buffer);
  buf[0] = opcode;
  view.setBigUint64(1, BigInt(content.length), true);
  buf.set(content, 9);
  return buf;
}

async function rewrite(records, file, useChunks) {
  const sink = new FileSink(file);
  const writer = new McapWriter({ writable: sink, useChunks, chunkSize: 4096 });
  const schemaIds = new Map();
  const channelIds = new Map();
  let messages = 0;
  let spliced = 0;
  for (const rec of records) {
    switch (rec.type) {
      case "Header":
        await writer.start({ profile: rec.profile, library: "@mcap/core McapWriter (jointflow foreign-writer test)" });
        await writer.addAttachment({
          name: "notes.txt",
          logTime: 0n,
          createTime: 0n,
          mediaType: "text/plain",
          data: new TextEncoder().encode("an attachment the jointflow reader must skip"),
        });
        await writer.addMetadata({ name: "x-foreign.writer", metadata: new Map([["tool", "@mcap/core"]]) });
        break;
      case "Schema":
        schemaIds.set(rec.id, await writer.registerSchema({ name: rec.name, encoding: rec.encoding, data: rec.data }));
        break;
      case "Channel":
        channelIds.set(
          rec.id,
          await writer.registerChannel({
            topic: rec.topic,
            messageEncoding: rec.messageEncoding,
            schemaId: schemaIds.get(rec.schemaId),
            metadata: rec.metadata,
          }),
        );
        break;
      case "Message":
        await writer.addMessage({ ...rec, channelId: channelIds.get(rec.channelId) });
        if (!useChunks && ++messages % 97 === 0) {
          await sink.write(privateRecord(0x80 + (spliced % 0x7f), new TextEncoder().encode("private")));
          spliced++;
        }
        break;
      case "Metadata":
        await writer.addMetadata({ name: rec.name, metadata: rec.metadata });
        break;
    }
  }
  await writer.end();
  sink.close();
  if (spliced > 0) fixDataCrc(file);
  return spliced;
}

// The writer's DataEnd CRC covers only the bytes it wrote itself; recompute it over the whole
// data section including the spliced records (the DataEnd record sits just before the summary,
// whose start the footer gives; the summary CRC does not cover DataEnd).
function fixDataCrc(file) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const view = new DataView(bytes.buffer);
  const footer = bytes.length - 8 - 29;
  if (bytes[footer] !== 0x02) throw new Error(`${file}: no footer where expected`);
  let dataEnd = Number(view.getBigUint64(footer + 9, true)) - 13;
  if (dataEnd < 0) dataEnd = footer - 13;  // no summary: DataEnd is right before the footer
  if (bytes[dataEnd] !== 0x0f) throw new Error(`${file}: no DataEnd record where expected`);
  view.setUint32(dataEnd + 9, crc32(bytes.subarray(0, dataEnd)), true);
  fs.writeFileSync(file, bytes);
}

(async () => {
  const records = readRecords(source);
  const n = records.filter((r) => r.type === "Message").length;
  await rewrite(records, outChunked, true);
  const spliced = await rewrite(records, outPlain, false);
  if (spliced === 0) throw new Error("no private records were spliced in");
  // The copies must be valid MCAP for the reference reader too, else the test proves nothing.
  for (const f of [outChunked, outPlain]) {
    const copy = readRecords(f).filter((r) => r.type === "Message").length;
    if (copy !== n) throw new Error(`${f}: ${copy} messages, the source has ${n}`);
  }
  console.log(`wrote ${outChunked} and ${outPlain}: ${n} messages each, ${spliced} private records spliced`);
})().catch((e) => {
  console.error("FAIL: " + e.message);
  process.exit(1);
});
