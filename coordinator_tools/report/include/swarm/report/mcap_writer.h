#pragma once
/// An MCAP writer (https://mcap.dev/spec, version 0) written for this project: Debian ships no
/// C++ MCAP library and the build takes no sources from outside its packages. It writes a
/// chunked, indexed file: messages (with the schema and channel records before them) in
/// uncompressed chunks, each followed by its message indexes; metadata records; data end with
/// the data section's CRC32; a summary (schemas, channels, statistics, metadata indexes, chunk
/// indexes) with one summary offset per group; the footer with the summary CRC32.

#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace swarm::report {

/// How the writer groups messages into chunks.
struct McapWriterOptions {
  /// A chunk is closed once its uncompressed records reach this many bytes (readers load one
  /// chunk at a time; Foxglove's own writers default to about 1 MiB).
  std::uint64_t chunk_size_bytes = 1024 * 1024;
  /// Empty string when valid, else the field and its bad value.
  std::string validate() const;
};

/// CRC-32 (ISO-HDLC, reflected polynomial 0xEDB88320) of `data`, continuing from `crc` (the CRC
/// of the bytes before, 0 for none): the checksum MCAP puts in chunks, data end and footer.
std::uint32_t crc32(const std::string& data, std::uint32_t crc = 0);

/// Writes records to a binary stream in file order. Not thread-safe.
class McapWriter {
 public:
  /// Writes the magic and the header record (profile, library) to `out`, which must outlive
  /// the writer and be opened in binary mode. Throws std::invalid_argument for bad options.
  McapWriter(std::ostream& out, const std::string& profile, const std::string& library,
             const McapWriterOptions& options = {});

  /// Registers a schema (encoding e.g. "jsonschema"); returns its id (> 0).
  std::uint16_t addSchema(const std::string& name, const std::string& encoding,
                          const std::string& data);
  /// Registers a channel on a topic; returns its id. Throws std::invalid_argument for an
  /// unknown schema id (0 is allowed: a schemaless channel).
  std::uint16_t addChannel(std::uint16_t schema_id, const std::string& topic,
                           const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  /// Writes one message into the open chunk; times are nanoseconds since the UNIX epoch.
  /// Throws std::invalid_argument for an unknown channel or after finish().
  void writeMessage(std::uint16_t channel_id, std::uint64_t log_time_ns,
                    std::uint64_t publish_time_ns, const std::string& data);
  /// Writes a metadata record (outside chunks) and indexes it in the summary.
  void writeMetadata(const std::string& name, const std::map<std::string, std::string>& entries);
  /// Closes the open chunk, writes data end, the summary, the summary offsets, the footer and
  /// the closing magic. Later calls do nothing.
  void finish();

  /// Messages written so far on a channel.
  std::uint64_t messageCount(std::uint16_t channel_id) const;

 private:
  /// Where a closed chunk and its message indexes lie, for its chunk index record.
  struct ChunkIndex {
    std::uint64_t start_ns = 0, end_ns = 0, offset = 0, length = 0;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length = 0, records_size = 0;
  };
  struct MetadataIndex {
    std::uint64_t offset = 0, length = 0;
    std::string name;
  };
  struct Schema {
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t schema_id = 0;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
  };

  void emit(std::uint8_t opcode, const std::string& body);
  void writeRaw(const std::string& bytes);
  void appendToChunk(std::uint8_t opcode, const std::string& body);
  void closeChunk();
  std::string schemaBody(std::uint16_t id) const;
  std::string channelBody(std::uint16_t id) const;

  std::ostream& out_;
  McapWriterOptions options_;
  std::uint64_t position_ = 0;
  std::uint32_t crc_ = 0;  ///< running CRC of the section being written (data, then summary)
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::map<std::uint16_t, std::uint64_t> counts_;
  std::map<std::uint16_t, std::uint32_t> sequences_;
  std::uint64_t message_count_ = 0;
  std::uint64_t first_time_ns_ = UINT64_MAX;
  std::uint64_t last_time_ns_ = 0;
  std::string chunk_;  ///< records of the open chunk
  std::uint64_t chunk_start_ns_ = UINT64_MAX;
  std::uint64_t chunk_end_ns_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_messages_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  bool finished_ = false;
};

}  // namespace swarm::report
