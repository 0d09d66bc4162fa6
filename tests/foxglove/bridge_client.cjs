// Test client of jointflow-foxglove, built on the reference client (@foxglove/ws-protocol's
// FoxgloveClient over the `ws` package). Checks the handshake, subscribes to every advertised
// channel, decodes each message with the schema the server advertised (protobufjs, from the
// base64 FileDescriptorSet) and writes what it received as JSON for foxglove_it.py to compare.
//   node bridge_client.cjs DEPS_DIR URL OUT_JSON EXPECTED_ANGLES
// Prints "subscribed N" once every channel is subscribed; exits 0 after EXPECTED_ANGLES angles
// (plus 1 s for any extra), 1 on a protocol error or after 180 s.
"use strict";
const path = require("path");
const fs = require("fs");
const [deps, url, outPath, expectedText] = process.argv.slice(2);
const mod = (name) => require(path.join(deps, "node_modules", name));
const { FoxgloveClient } = mod("@foxglove/ws-protocol");
const WebSocket = mod("ws");
const protobuf = mod("protobufjs");
const descriptor = mod("protobufjs/ext/descriptor");
const expected = Number(expectedText);

function fail(msg) {
  console.error("bridge_client: FAIL: " + msg);
  process.exit(1);
}
setTimeout(() => fail("timed out after 180 s"), 180000).unref();

// 1. A connection that does not ask for the subprotocol must be refused.
function checkRefusal() {
  return new Promise((resolve) => {
    const bare = new WebSocket(url);
    bare.on("open", () => fail("a connection without the foxglove.websocket.v1 subprotocol was accepted"));
    bare.on("unexpected-response", (_req, res) => resolve(res.statusCode));
    bare.on("error", () => resolve("error"));
  });
}

// uint64/int64 fields come as Long objects or numbers: keep them exact, as strings.
function plain(obj) {
  const out = {};
  for (const [k, v] of Object.entries(obj)) {
    if (v !== null && typeof v === "object" && "low" in v && "high" in v) out[k] = v.toString();
    else if (typeof v === "number" && Number.isNaN(v)) out[k] = "NaN"; // JSON has no NaN
    else if (Array.isArray(v)) out[k] = v.slice();
    else out[k] = v;
  }
  return out;
}

// 2. A malformed request gets an error status (level 2), not a crash or a closed server.
function checkGarbage() {
  return new Promise((resolve) => {
    const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    ws.on("open", () => ws.send("{not json"));
    ws.on("message", (data, isBinary) => {
      if (isBinary) return;
      const m = JSON.parse(data.toString());
      if (m.op === "status") {
        ws.close();
        resolve(m);
      }
    });
    ws.on("error", (e) => fail("garbage check: " + e.message));
  });
}

async function main() {
  const refused = await checkRefusal();
  const garbageStatus = await checkGarbage();
  const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const types = new Map(); // subscription id -> {topic, type}
  const received = {}; // topic -> [decoded messages]
  const result = { refused: String(refused), garbageStatus, serverInfo: null, channels: [], received, statuses: [], timestamps: {} };
  let angles = 0;
  let finishing = false;
  const finish = () => {
    if (finishing) return;
    finishing = true;
    setTimeout(() => {
      fs.writeFileSync(outPath, JSON.stringify(result));
      client.close();
      process.exit(0);
    }, 1000);
  };
  client.on("error", (e) => fail("client error: " + (e && e.message)));
  client.on("serverInfo", (info) => { result.serverInfo = info; });
  client.on("status", (s) => { result.statuses.push(s); });
  client.on("advertise", (channels) => {
    for (const ch of channels) {
      if (ch.encoding !== "protobuf" || ch.schemaEncoding !== "protobuf") fail("channel " + ch.topic + " is not protobuf");
      const fds = descriptor.FileDescriptorSet.decode(Buffer.from(ch.schema, "base64"));
      const root = protobuf.Root.fromDescriptor(fds);
      const type = root.lookupType(ch.schemaName);
      const sub = client.subscribe(ch.id);
      types.set(sub, { topic: ch.topic, type });
      received[ch.topic] = [];
      result.timestamps[ch.topic] = [];
      result.channels.push({ id: ch.id, topic: ch.topic, schemaName: ch.schemaName });
    }
    console.log("subscribed " + channels.length);
  });
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const t = types.get(subscriptionId);
    if (!t) fail("message for unknown subscription " + subscriptionId);
    const msg = t.type.toObject(t.type.decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength)), {
      longs: String, defaults: false });
    received[t.topic].push(plain(msg));
    result.timestamps[t.topic].push(timestamp.toString());
    if (t.topic === "jointflow/angle" && ++angles >= expected) finish();
  });
}
main().catch((e) => fail(String(e && e.stack)));
