// Independent reader for pivot tap recordings: npm's @mcap/core parses the container and
// Foxglove's OMG IDL parser + CDR/XCDR decoder decode each message from the schema text alone.
// Prints one JSON line per message: {"topic","log_time","publish_time","hex","value"}.
import { readFileSync } from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress } from "fzstd";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const file = process.argv[2];
const bytes = new Uint8Array(readFileSync(file));
const decompressHandlers = { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) };
const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
stream.append(bytes);
const schemas = new Map(), channels = new Map(), readers = new Map();
let footer = false, count = 0;
const plain = (_k, v) => (typeof v === "bigint" ? (v >= Number.MIN_SAFE_INTEGER && v <= Number.MAX_SAFE_INTEGER ? Number(v) : v.toString()) : v instanceof Float32Array || v instanceof Float64Array || v instanceof Int32Array || v instanceof Uint8Array || v instanceof Int16Array || v instanceof Uint32Array || v instanceof Uint16Array || v instanceof Int8Array ? Array.from(v) : v);
for (let r; (r = stream.nextRecord()); ) {
  if (r.type === "Schema") schemas.set(r.id, r);
  else if (r.type === "Channel") {
    channels.set(r.id, r);
    const s = schemas.get(r.schemaId);
    if (s.encoding !== "omgidl") throw new Error(`schema encoding ${s.encoding}`);
    readers.set(r.id, new MessageReader(s.name, parseIDL(new TextDecoder().decode(s.data))));
  } else if (r.type === "Message") {
    const value = readers.get(r.channelId).readMessage(r.data);
    const hex = Buffer.from(r.data).toString("hex");
    process.stdout.write(JSON.stringify({ topic: channels.get(r.channelId).topic, log_time: r.logTime.toString(),
      publish_time: r.publishTime.toString(), hex, value }, plain) + "\n");
    ++count;
  } else if (r.type === "Footer") footer = true;
}
if (!footer) throw new Error("no footer");
// The summary section as an indexed reader (Foxglove's way of opening a file) sees it too.
const readable = { size: async () => BigInt(bytes.length), read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)) };
const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
let indexedCount = 0;
for await (const _m of indexed.readMessages()) ++indexedCount;
if (indexedCount !== count) throw new Error(`indexed reader: ${indexedCount} messages, stream reader: ${count}`);
const stats = indexed.statistics;
if (!stats || Number(stats.messageCount) !== count) throw new Error(`statistics: ${stats && stats.messageCount} messages, read ${count}`);
process.stderr.write(`read_mcap: ${count} messages, ${channels.size} channels, ${indexed.chunkIndexes.length} chunks (indexed reader agrees)\n`);
