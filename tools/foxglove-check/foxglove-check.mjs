#!/usr/bin/env node
// Test-only: an independent Foxglove WebSocket client (@foxglove/ws-protocol, the one Foxglove's
// own tools use) against `glassfuse foxglove`. It lists the advertised channels, subscribes to all,
// decodes every message with the schema its channel advertises (ROS 2 CDR through
// @foxglove/rosmsg + @foxglove/rosmsg2-serialization, JSON through JSON.parse), optionally does a
// parameter get/set round trip and keeps a second client that never reads, then prints one JSON
// summary on stdout for the C++ test to judge.
//
// Usage: foxglove-check.mjs URL [--frames N] [--idle S] [--timeout S] [--set NAME=VALUE] [--stalled-client]
//                            [--layout LAYOUT]   (LAYOUT: which of its panels' topics were advertised)
import wsProtocol from "@foxglove/ws-protocol";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import WebSocket from "ws";
import { readFileSync } from "node:fs";
import { layoutTopics } from "./layout-topics.mjs";

const { FoxgloveClient } = wsProtocol;

const args = process.argv.slice(2);
const url = args[0];
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const frames = Number(option("--frames", "50"));
const timeoutS = Number(option("--timeout", "60"));
const setArg = option("--set", undefined);
const stalled = args.includes("--stalled-client");
const layoutPath = option("--layout", undefined);
if (!url) {
  console.error("usage: foxglove-check.mjs URL [--frames N] [--timeout S] [--set NAME=VALUE] [--stalled-client]");
  process.exit(2);
}

const summary = { serverInfo: null, channels: {}, statuses: [], parameters: {}, errors: [] };
const readers = new Map(); // channel id -> decode function
const stamps = {}; // topic -> [header stamp ns as string]
const latencies = []; // ms, per fused frame
const latencyByStamp = new Map(); // stamp -> ms, to subtract the node's processing (from the detections)
const processingByStamp = new Map(); // stamp -> ms
const timingByStamp = new Map(); // stamp -> the bridge's /glassfuse/bridge/frames message
// The wall clock in ms with sub-ms resolution (Date.now() has whole ms): the bridge's and the node's
// times are on the same machine's clock.
const nowMs = () => performance.timeOrigin + performance.now();
const stampMs = (stamp) => Number(BigInt(stamp) / 1000n) / 1000;

function decoderFor(channel) {
  if (channel.encoding === "cdr" && channel.schemaEncoding === "ros2msg") {
    const reader = new MessageReader(parse(channel.schema, { ros2: true }));
    return (data) => reader.readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  }
  if (channel.encoding === "json") {
    JSON.parse(channel.schema); // the advertised JSON schema must itself be JSON
    const text = new TextDecoder();
    return (data) => JSON.parse(text.decode(data));
  }
  throw new Error(`no decoder for encoding ${channel.encoding} / schema encoding ${channel.schemaEncoding}`);
}

function stampOf(message) {
  const s = message?.header?.stamp;
  return s ? (BigInt(s.sec) * 1000000000n + BigInt(s.nanosec)).toString() : undefined;
}

function connect() {
  return new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
}

const client = connect();
let finished = false;
let parameterStep = setArg ? "get" : "done";
const [setName, setValueText] = setArg ? setArg.split("=") : [];

function finish(code) {
  if (finished) return;
  finished = true;
  summary.stamps = stamps;
  if (layoutPath) {
    const wanted = layoutTopics(JSON.parse(readFileSync(layoutPath, "utf8")));
    const topics = [...wanted.keys()].sort().map((t) => ({ topic: t, panel: wanted.get(t), schema: summary.channels[t]?.schemaName ?? null }));
    summary.layout = { topics, missing: topics.filter((t) => t.schema === null).map((t) => t.topic) };
  }
  const sorted = [...latencies].sort((a, b) => a - b);
  const at = (q) => (sorted.length ? sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))] : null);
  summary.latencyMs = { count: sorted.length, p50: at(0.5), p99: at(0.99), max: sorted.at(-1) ?? null };
  // Less the node's processing of the same frame: about node publish -> this client (the replay ->
  // node hop and the node's queueing stay in).
  const after = [...latencyByStamp].filter(([s]) => processingByStamp.has(s)).map(([s, ms]) => ms - processingByStamp.get(s));
  after.sort((a, b) => a - b);
  const q = (x) => (after.length ? after[Math.min(after.length - 1, Math.floor(x * after.length))] : null);
  summary.afterProcessingMs = { count: after.length, p50: q(0.5), p99: q(0.99), max: after.at(-1) ?? null };
  // From the bridge's per-frame times (ms after the stamp): node publish -> this client, and its parts.
  const stats = (values) => {
    const v = values.filter((x) => typeof x === "number" && Number.isFinite(x)).sort((a, b) => a - b);
    const at = (x) => (v.length ? v[Math.min(v.length - 1, Math.floor(x * v.length))] : null);
    return { count: v.length, p50: at(0.5), p99: at(0.99), max: v.at(-1) ?? null };
  };
  const timed = [...latencyByStamp].filter(([s]) => timingByStamp.has(s)).map(([s, ms]) => [timingByStamp.get(s), ms]);
  const part = (f) => stats(timed.map(([t, ms]) => f(t, ms)));
  const gap = (a, b) => (t) => (t[a] == null || t[b] == null ? null : t[b] - t[a]);
  summary.nodePublishMs = {
    toClient: part((t, ms) => (t.published_ms == null ? null : ms - t.published_ms)),
    ddsToBridge: part(gap("published_ms", "received_ms")),
    handoff: part(gap("received_ms", "taken_ms")),
    decodeEncode: part(gap("taken_ms", "depth_queued_ms")),
    websocket: part((t, ms) => (t.depth_queued_ms == null ? null : ms - t.depth_queued_ms)),
    stampToPublish: part((t) => t.published_ms),
  };
  // uint64 fields decode as BigInt, which JSON has no spelling for: a number.
  console.log(JSON.stringify(summary, (k, v) => (typeof v === "bigint" ? Number(v) : v)));
  process.exit(code);
}
setTimeout(() => {
  summary.errors.push(`timeout after ${timeoutS} s`);
  finish(1);
}, timeoutS * 1000);

// Done once the fused stream ended (nothing for --idle seconds) after at least --frames frames and
// the parameter round trip: every frame the bridge forwarded is counted, so a test can compare.
const idleS = Number(option("--idle", "3"));
let lastMessage = Date.now();
function maybeDone() {
  lastMessage = Date.now();
}
setInterval(() => {
  const fused = summary.channels["/glassfuse/fused_depth"];
  if (fused && fused.count >= frames && parameterStep === "done" && Date.now() - lastMessage > idleS * 1000) {
    finish(summary.errors.length === 0 ? 0 : 1);
  }
}, 100);

client.on("serverInfo", (info) => {
  summary.serverInfo = info;
});
// An error status while a parameter request waits is its refusal (a server without the parameters
// capability answers so): a refused get still tries the set, a refused set ends the round trip.
client.on("status", (s) => {
  summary.statuses.push(s);
  if (s.level !== 2) return;
  if (parameterStep === "waiting-before") sendSet();
  else if (parameterStep === "waiting-set") parameterStep = "done";
});
client.on("error", (e) => summary.errors.push(`client error: ${e?.message ?? e}`));
client.on("close", () => {
  if (!finished) {
    summary.errors.push("connection closed by the server");
    finish(1);
  }
});
client.on("advertise", (channels) => {
  for (const channel of channels) {
    const entry = {
      id: channel.id, topic: channel.topic, encoding: channel.encoding, schemaName: channel.schemaName,
      schemaEncoding: channel.schemaEncoding, count: 0, decodeErrors: 0, last: null,
    };
    summary.channels[channel.topic] = entry;
    try {
      const decode = decoderFor(channel);
      const subscription = client.subscribe(channel.id);
      readers.set(subscription, { entry, decode });
    } catch (e) {
      summary.errors.push(`${channel.topic}: ${e.message}`);
    }
  }
  if (setArg && parameterStep === "get") {
    client.getParameters([setName], "before");
    parameterStep = "waiting-before";
  }
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const receivedMs = nowMs(); // the receipt, before this client's own decoding
  const r = readers.get(subscriptionId);
  if (!r) return summary.errors.push(`message for unknown subscription ${subscriptionId}`);
  try {
    const message = r.decode(data);
    r.entry.count += 1;
    const stamp = stampOf(message) ?? (message?.transforms?.[0] ? stampOf(message.transforms[0]) : undefined);
    if (stamp) (stamps[r.entry.topic] ??= []).push(stamp);
    // Latency from the frame's stamp (the sensor's publish time on the wall clock) to this client.
    if (stamp && r.entry.topic === "/glassfuse/fused_depth") {
      const ms = receivedMs - stampMs(stamp);
      latencies.push(ms);
      latencyByStamp.set(stamp, ms);
    }
    if (stamp && r.entry.topic === "/glassfuse/bridge/frames") timingByStamp.set(stamp, message);
    if (stamp && r.entry.topic === "/glassfuse/detections") processingByStamp.set(stamp, message.processing_us / 1000);
    // Keep the last message, images without their pixels.
    if (message && typeof message === "object" && "data" in message && message.data?.length > 64) {
      r.entry.last = { ...message, data: `${message.data.length} bytes` };
    } else {
      r.entry.last = message;
    }
    r.entry.lastLogTime = timestamp.toString();
  } catch (e) {
    r.entry.decodeErrors += 1;
    summary.errors.push(`${r.entry.topic}: ${e.message}`);
  }
  if (r.entry.topic === "/glassfuse/fused_depth") maybeDone();
});
function sendSet() {
  const value = Number.isNaN(Number(setValueText)) ? setValueText : Number(setValueText);
  client.setParameters([{ name: setName, value }], "set");
  parameterStep = "waiting-set";
}
client.on("parameterValues", ({ parameters, id }) => {
  summary.parameters[id ?? "update"] = parameters;
  if (id === "before") {
    sendSet();
  } else if (id === "set") {
    parameterStep = "done";
    maybeDone();
  }
});

// A second connection that subscribes to everything and then never reads: its socket is paused,
// so the server's writes to it back up (the bridge must drop its oldest, not slow the first).
if (stalled) {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const slow = new FoxgloveClient({ ws });
  slow.on("advertise", (channels) => {
    for (const channel of channels) slow.subscribe(channel.id);
    setTimeout(() => ws._socket?.pause(), 50);
  });
  slow.on("error", () => {});
}
