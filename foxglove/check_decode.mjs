// Decode every message of a shipvib bag the way Foxglove does: its MCAP reader (@mcap/core) and its
// ROS 2 message parser and CDR decoder (@foxglove/rosmsg, @foxglove/rosmsg2-serialization).
//
//   node check_decode.mjs BAG_DIR_OR_MCAP...      (make foxglove-check BAG=<bag directory>)
//
// For each topic: its schema, the messages read, and the errors. A message is an error when it does
// not decode with its channel's schema, or decodes leaving bytes unread beyond the padding to a
// multiple of 4 bytes that a ROS 2 middleware may add (a schema that does not match the payload).
// Exit status 0 only if there are messages and no error.

import { readdirSync, readFileSync, statSync } from "node:fs";
import { join } from "node:path";

import { McapStreamReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

function mcapFiles(path) {
  if (!statSync(path).isDirectory()) return [path];
  return readdirSync(path).filter((f) => f.endsWith(".mcap")).sort().map((f) => join(path, f));
}

function check(file) {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(readFileSync(file));
  const schemas = new Map();
  const channels = new Map();
  const decoders = new Map();
  const topics = new Map();
  let record;
  while ((record = reader.nextRecord()) !== undefined) {
    if (record.type === "Schema") {
      schemas.set(record.id, record);
    } else if (record.type === "Channel") {
      channels.set(record.id, record);
    } else if (record.type === "Message") {
      const channel = channels.get(record.channelId);
      const schema = schemas.get(channel.schemaId);
      const stats = topics.get(channel.topic) ?? { schema: schema.name, messages: 0, errors: 0, first: "" };
      topics.set(channel.topic, stats);
      stats.messages += 1;
      try {
        if (channel.messageEncoding !== "cdr" || schema.encoding !== "ros2msg") {
          throw new Error(`encoding ${channel.messageEncoding}, schema encoding ${schema.encoding}`);
        }
        let decoder = decoders.get(schema.id);
        if (decoder === undefined) {
          decoder = new MessageReader(parse(new TextDecoder().decode(schema.data), { ros2: true }));
          decoders.set(schema.id, decoder);
        }
        decoder.readMessage(record.data);
        const left = record.data.byteLength - decoder.lastReadByteLength();
        if (left > 0 && !(left < 4 && record.data.byteLength % 4 === 0)) {  // more than padding to 4 bytes
          throw new Error(`${left} bytes left over`);
        }
      } catch (err) {
        stats.errors += 1;
        stats.first ||= String(err.message ?? err);
      }
    }
  }
  if (!reader.done()) throw new Error(`${file}: ${reader.bytesRemaining()} bytes after the last record`);
  return topics;
}

let failed = false;
const args = process.argv.slice(2);
if (args.length === 0) {
  console.error("usage: node check_decode.mjs BAG_DIR_OR_MCAP...");
  process.exit(2);
}
for (const path of args) {
  for (const file of mcapFiles(path)) {
    const topics = check(file);
    let messages = 0;
    let errors = 0;
    console.log(file);
    for (const [topic, s] of [...topics].sort()) {
      console.log(`  ${topic.padEnd(28)} ${s.schema.padEnd(36)} ${String(s.messages).padStart(7)} messages, ` +
        `${s.errors} errors${s.first ? ` (first: ${s.first})` : ""}`);
      messages += s.messages;
      errors += s.errors;
    }
    console.log(`  ${topics.size} topics, ${messages} messages, ${errors} errors`);
    failed ||= errors > 0 || messages === 0;
  }
}
process.exit(failed ? 1 : 0);
