// Opens a URL in headless Chromium, lets it run for a fixed time in real time, then saves the
// rendered DOM (document.documentElement.outerHTML, what --dump-dom prints), a PNG screenshot and
// the page's window.jfStats as JSON. Drives Chromium over the DevTools protocol on
// --remote-debugging-pipe (JSON messages separated by NUL on file descriptors 3 and 4), so it needs
// only Node's built-in modules (Node 20 has no built-in WebSocket client).
// Why not --dump-dom: it dumps at the load event, before the live stream has delivered anything,
// and --virtual-time-budget never expires while the Server-Sent-Events request stays open.
// Usage: node cdp_observe.cjs CHROMIUM URL OBSERVE_MS OUT_PREFIX PROFILE_DIR [STATUS_URL]
// Writes OUT_PREFIX.dom.html, OUT_PREFIX.text.txt (document.body.innerText: the text a user sees),
// OUT_PREFIX.png, OUT_PREFIX.stats.json; logs jfStats every second.
// With STATUS_URL (the server's /status, loopback only), it is read every second while the page is
// open, and OUT_PREFIX.status.json gets {"max_clients": .., "last": <last answer>}.
"use strict";
const { spawn } = require("child_process");
const fs = require("fs");

const [chromium, url, observeArg, out, profile, statusUrl] = process.argv.slice(2);
if (!chromium || !url || !observeArg || !out || !profile) {
  console.error("usage: node cdp_observe.cjs CHROMIUM URL OBSERVE_MS OUT_PREFIX PROFILE_DIR");
  process.exit(2);
}
const observeMs = Number(observeArg);
const W = 1200, H = 800;
const serverStatus = { max_clients: 0, last: null };

const child = spawn(chromium, [
  "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync",
  "--user-data-dir=" + profile, "--window-size=" + W + "," + H, "--remote-debugging-pipe", "about:blank",
], { stdio: ["ignore", "ignore", "pipe", "pipe", "pipe"] });
let chromeLog = "";
child.stderr.on("data", d => { chromeLog += d; if (chromeLog.length > 200000) chromeLog = chromeLog.slice(-100000); });
const toChrome = child.stdio[3], fromChrome = child.stdio[4];

let nextId = 1, buf = "", done = false;
const pending = new Map();
fromChrome.on("data", chunk => {
  buf += chunk.toString("utf8");
  let z;
  while ((z = buf.indexOf("\0")) >= 0) {
    const msg = JSON.parse(buf.slice(0, z));
    buf = buf.slice(z + 1);
    if (msg.id && pending.has(msg.id)) {
      const { resolve, reject, method } = pending.get(msg.id);
      pending.delete(msg.id);
      if (msg.error) reject(new Error(method + ": " + JSON.stringify(msg.error)));
      else resolve(msg.result);
    }
  }
});
function send(method, params = {}, sessionId) {
  const id = nextId++;
  const m = { id, method, params };
  if (sessionId) m.sessionId = sessionId;
  return new Promise((resolve, reject) => {
    pending.set(id, { resolve, reject, method });
    toChrome.write(JSON.stringify(m) + "\0");
  });
}
const sleep = ms => new Promise(r => setTimeout(r, ms));

function fail(msg) {
  console.error("cdp_observe: " + msg);
  fs.writeFileSync(out + ".chromium.log", chromeLog);
  try { child.kill("SIGKILL"); } catch (e) { /* already gone */ }
  process.exit(1);
}
child.on("exit", code => { if (!done) fail("chromium exited early (" + code + "), see " + out + ".chromium.log"); });
const guard = setTimeout(() => fail("no answer from chromium within " + (observeMs + 60000) + " ms"), observeMs + 60000);

(async () => {
  const { targetId } = await send("Target.createTarget", { url: "about:blank" });
  const { sessionId } = await send("Target.attachToTarget", { targetId, flatten: true });
  await send("Emulation.setDeviceMetricsOverride", { width: W, height: H, deviceScaleFactor: 1, mobile: false }, sessionId);
  await send("Page.enable", {}, sessionId);
  const nav = await send("Page.navigate", { url }, sessionId);
  if (nav.errorText) fail("navigation to " + url + " failed: " + nav.errorText);
  const statsJs = "JSON.stringify(window.jfStats || null)";
  const t0 = Date.now();
  let stats = "null";
  while (Date.now() - t0 < observeMs) {
    await sleep(Math.min(1000, observeMs - (Date.now() - t0)));
    const r = await send("Runtime.evaluate", { expression: statsJs, returnByValue: true }, sessionId);
    stats = r.result.value;
    console.log("t=" + ((Date.now() - t0) / 1000).toFixed(1) + "s jfStats=" + stats);
    if (statusUrl) {
      try {
        const st = await (await fetch(statusUrl, { signal: AbortSignal.timeout(2000) })).json();
        serverStatus.max_clients = Math.max(serverStatus.max_clients, st.clients);
        serverStatus.last = st;
      } catch (e) {
        console.log("status: " + e.message);
      }
    }
  }
  if (statusUrl) fs.writeFileSync(out + ".status.json", JSON.stringify(serverStatus) + "\n");
  const dom = await send("Runtime.evaluate", { expression: "document.documentElement.outerHTML", returnByValue: true }, sessionId);
  fs.writeFileSync(out + ".dom.html", "<!DOCTYPE html>\n" + dom.result.value + "\n");
  // What a user sees as text (innerText leaves out hidden elements).
  const text = await send("Runtime.evaluate", { expression: "document.body.innerText", returnByValue: true }, sessionId);
  fs.writeFileSync(out + ".text.txt", text.result.value + "\n");
  fs.writeFileSync(out + ".stats.json", (stats || "null") + "\n");
  const shot = await send("Page.captureScreenshot", { format: "png" }, sessionId);
  fs.writeFileSync(out + ".png", Buffer.from(shot.data, "base64"));
  done = true;
  clearTimeout(guard);
  await send("Browser.close").catch(() => {});
  await Promise.race([new Promise(r => child.once("exit", r)), sleep(5000)]);
  try { child.kill("SIGKILL"); } catch (e) { /* gone */ }
  fs.writeFileSync(out + ".chromium.log", chromeLog);
  process.exit(0);
})().catch(e => fail(e.message));
