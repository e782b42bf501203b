// Test-only, independent of glassfuse's C++: the MCAP and ROS 2 CDR packages Foxglove itself uses.
//   node mcap-check.mjs read FILE         every message of FILE, decoded from its schema, one JSON line each
//                                         (read twice: seeking through the summary and index, and
//                                         streaming with CRC checks; the two must agree)
//   node mcap-check.mjs layout LAYOUT FILE  every topic a Foxglove layout (docs/foxglove/layout.json) shows,
//                                         whether FILE has a channel for it and with which schema, one JSON line
//   node mcap-check.mjs write FILE none|zstd FRAMES WIDTH HEIGHT
//                                         a synthetic ROS 2 recording for glassfuse's importer to read
import { McapIndexedReader, McapStreamReader, McapWriter } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader, MessageWriter } from "@foxglove/rosmsg2-serialization";
import lz4 from "@foxglove/wasm-lz4";
import zstd from "@foxglove/wasm-zstd";
import { createHash } from "node:crypto";
import { readFileSync, writeFileSync } from "node:fs";
import { layoutTopics } from "../foxglove-check/layout-topics.mjs";

await lz4.isLoaded;
await zstd.isLoaded;
const decompressHandlers = {
  lz4: (data, size) => lz4(data, Number(size)),
  zstd: (data, size) => zstd.decompress(data, Number(size)),
};

// Byte arrays become their length, byte sum and SHA-256, so a 600 kB image is one short JSON field.
function plain(value) {
  if (value instanceof Uint8Array) {
    let sum = 0;
    for (const b of value) sum += b;
    return { bytes: value.length, sum, sha256: createHash("sha256").update(value).digest("hex") };
  }
  if (ArrayBuffer.isView(value)) return Array.from(value);
  if (Array.isArray(value)) return value.map(plain);
  if (typeof value === "bigint") return value.toString();
  if (value && typeof value === "object") return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, plain(v)]));
  return value;
}

async function read(path) {
  const bytes = readFileSync(path);
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const decoders = new Map();
  const seen = [];
  for await (const m of indexed.readMessages({ validateCrcs: true })) {
    const channel = indexed.channelsById.get(m.channelId);
    const schema = indexed.schemasById.get(channel.schemaId);
    if (!decoders.has(schema.id)) {
      if (schema.encoding !== "ros2msg" || channel.messageEncoding !== "cdr") throw new Error(`channel ${channel.topic}: ${schema.encoding}/${channel.messageEncoding}`);
      decoders.set(schema.id, new MessageReader(parse(new TextDecoder().decode(schema.data), { ros2: true })));
    }
    const message = decoders.get(schema.id).readMessage(m.data);
    seen.push({ topic: channel.topic, schema: schema.name, log_time: m.logTime.toString(), sequence: m.sequence, message: plain(message) });
  }
  // The same file streamed from the start, chunk CRCs checked: the same messages in the same order.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  // (The indexed read is in log-time order, the stream in file order: compared as sets.)
  const indexedKeys = new Set(seen.map((s) => `${s.topic}/${s.sequence}/${s.log_time}`));
  const channelTopics = new Map();
  let streamed = 0, dataEnd = false, footer = false;
  for (let r; (r = stream.nextRecord()); ) {
    if (r.type === "Channel") channelTopics.set(r.id, r.topic);
    if (r.type === "Message") {
      streamed++;
      const key = `${channelTopics.get(r.channelId)}/${r.sequence}/${r.logTime}`;
      if (!indexedKeys.delete(key)) throw new Error(`streamed message ${key} is not in the indexed read`);
    }
    if (r.type === "DataEnd") dataEnd = true;
    if (r.type === "Footer") footer = true;
  }
  if (!stream.done() || streamed !== seen.length || !dataEnd || !footer) throw new Error(`stream read ${streamed} of ${seen.length} messages, done=${stream.done()}`);
  const stats = indexed.statistics;
  // Channels declared without a single message: a reader (Foxglove's topic list) shows them as dead streams.
  const written = new Set(seen.map((s) => s.topic));
  const empty = [...indexed.channelsById.values()].map((c) => c.topic).filter((t) => !written.has(t));
  console.log(JSON.stringify({ summary: { messages: stats ? stats.messageCount.toString() : null, chunks: indexed.chunkIndexes.length, channels: indexed.channelsById.size, empty_channels: empty } }));
  for (const s of seen) console.log(JSON.stringify(s));
}

// The topics a layout's panels read (layout-topics.mjs), each with the file's schema for it.
async function layout(layoutPath, path) {
  const wanted = layoutTopics(JSON.parse(readFileSync(layoutPath, "utf8")));
  const bytes = readFileSync(path);
  const readable = { size: async () => BigInt(bytes.length), read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)) };
  const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const schemas = new Map();
  for (const c of indexed.channelsById.values()) schemas.set(c.topic, indexed.schemasById.get(c.schemaId).name);
  const topics = [...wanted.keys()].sort().map((t) => ({ topic: t, panel: wanted.get(t), schema: schemas.get(t) ?? null }));
  console.log(JSON.stringify({ topics, missing: topics.filter((t) => t.schema === null).map((t) => t.topic) }));
}

const HEADER = "================================================================================\n";
const TIME = "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";
const STD_HEADER = "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n";
const IMAGE = "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\nuint32 step\nuint8[] data\n" + HEADER + STD_HEADER + HEADER + TIME;
const CAMERA_INFO = "std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\nfloat64[] d\nfloat64[9] k\nfloat64[9] r\nfloat64[12] p\nuint32 binning_x\nuint32 binning_y\nRegionOfInterest roi\n" +
  HEADER + STD_HEADER + HEADER + TIME + HEADER + "MSG: sensor_msgs/RegionOfInterest\nuint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n";
const RANGE = "uint8 ULTRASOUND=0\nuint8 INFRARED=1\nstd_msgs/Header header\nuint8 radiation_type\nfloat32 field_of_view\nfloat32 min_range\nfloat32 max_range\nfloat32 range\n" + HEADER + STD_HEADER + HEADER + TIME;
const POSE = "std_msgs/Header header\ngeometry_msgs/Pose pose\n" + HEADER + STD_HEADER + HEADER + TIME + HEADER +
  "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n" + HEADER + "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n" + HEADER + "MSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n";

// Frame i: 16UC1 pixel (x, y) = (7x + 13y + 101i) % 5000 mm; stamps 1.7e18 + i * 100 ms; two
// ranges per frame, 1.5 + 0.01 i m (the second one +inf: "no echo"); a pose per frame.
async function write(path, compression, frames, width, height) {
  const chunks = [];
  let position = 0n;
  const writable = { write: async (b) => { chunks.push(Buffer.from(b)); position += BigInt(b.length); }, position: () => position };
  const writer = new McapWriter({
    writable,
    chunkSize: 256 * 1024,
    compressChunk: compression === "zstd" ? (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) }) : undefined,
  });
  await writer.start({ profile: "ros2", library: "mcap-check.mjs" });
  const channel = async (topic, name, text) => {
    const schemaId = await writer.registerSchema({ name, encoding: "ros2msg", data: new TextEncoder().encode(text) });
    const id = await writer.registerChannel({ topic, schemaId, messageEncoding: "cdr", metadata: new Map() });
    return { id, writer: new MessageWriter(parse(text, { ros2: true })) };
  };
  const depth = await channel("/camera/depth", "sensor_msgs/msg/Image", IMAGE);
  const info = await channel("/camera/info", "sensor_msgs/msg/CameraInfo", CAMERA_INFO);
  const range = await channel("/sonar", "sensor_msgs/msg/Range", RANGE);
  const pose = await channel("/pose", "geometry_msgs/msg/PoseStamped", POSE);
  const put = async (c, t, msg, sequence) => writer.addMessage({ channelId: c.id, sequence, logTime: t + 1000n, publishTime: t, data: c.writer.writeMessage(msg) });
  for (let i = 0; i < frames; i++) {
    const t = 1700000000000000000n + BigInt(i) * 100000000n;
    const stamp = { sec: Number(t / 1000000000n), nanosec: Number(t % 1000000000n) };
    const header = { stamp, frame_id: "cam" };
    const pixels = new Uint16Array(width * height);
    for (let y = 0; y < height; y++) for (let x = 0; x < width; x++) pixels[y * width + x] = (7 * x + 13 * y + 101 * i) % 5000;
    await put(info, t, { header, height, width, distortion_model: "plumb_bob", d: [], k: [500, 0, width / 2, 0, 501, height / 2, 0, 0, 1], r: [1, 0, 0, 0, 1, 0, 0, 0, 1], p: new Array(12).fill(0), binning_x: 0, binning_y: 0, roi: { x_offset: 0, y_offset: 0, height: 0, width: 0, do_rectify: false } }, i);
    await put(depth, t, { header, height, width, encoding: "16UC1", is_bigendian: 0, step: width * 2, data: new Uint8Array(pixels.buffer) }, i);
    await put(range, t, { header, radiation_type: 0, field_of_view: 0.35, min_range: 0.15, max_range: 6.45, range: 1.5 + 0.01 * i }, 2 * i);
    const t2 = t + 50000000n;
    await put(range, t2, { header: { stamp: { sec: Number(t2 / 1000000000n), nanosec: Number(t2 % 1000000000n) }, frame_id: "sonar" }, radiation_type: 0, field_of_view: 0.35, min_range: 0.15, max_range: 6.45, range: Infinity }, 2 * i + 1);
    await put(pose, t, { header, pose: { position: { x: i, y: 2 * i, z: 0.5 }, orientation: { x: 0, y: 0, z: 0, w: 1 } } }, i);
  }
  await writer.end();
  writeFileSync(path, Buffer.concat(chunks));
}

const [mode, path, ...rest] = process.argv.slice(2);
if (mode === "read") await read(path);
else if (mode === "layout") await layout(path, rest[0]);
else if (mode === "write") await write(path, rest[0], Number(rest[1]), Number(rest[2]), Number(rest[3]));
else {
  console.error("usage: node mcap-check.mjs read FILE | layout LAYOUT FILE | write FILE none|zstd FRAMES WIDTH HEIGHT");
  process.exit(2);
}
