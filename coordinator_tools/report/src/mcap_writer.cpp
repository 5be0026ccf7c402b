#include "swarm/report/mcap_writer.h"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace swarm::report {
namespace {

/// MCAP record opcodes (spec "Records").
constexpr std::uint8_t kOpHeader = 0x01;
constexpr std::uint8_t kOpFooter = 0x02;
constexpr std::uint8_t kOpSchema = 0x03;
constexpr std::uint8_t kOpChannel = 0x04;
constexpr std::uint8_t kOpMessage = 0x05;
constexpr std::uint8_t kOpChunk = 0x06;
constexpr std::uint8_t kOpMessageIndex = 0x07;
constexpr std::uint8_t kOpChunkIndex = 0x08;
constexpr std::uint8_t kOpStatistics = 0x0B;
constexpr std::uint8_t kOpMetadata = 0x0C;
constexpr std::uint8_t kOpMetadataIndex = 0x0D;
constexpr std::uint8_t kOpSummaryOffset = 0x0E;
constexpr std::uint8_t kOpDataEnd = 0x0F;
/// The 8-byte magic opening and closing every MCAP file.
constexpr char kMagic[] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
/// Bytes of a record's opcode and length prefix.
constexpr std::uint64_t kRecordPrefix = 9;

/// The 256-entry table of the reflected CRC-32 polynomial.
constexpr std::array<std::uint32_t, 256> crcTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = crcTable();

/// Little-endian integer of sizeof(T) bytes appended to a record body.
template <typename T>
void put(std::string& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

/// uint32 length-prefixed string (also the spec's "bytes" with uint32 length).
void putString(std::string& b, const std::string& s) {
  put<std::uint32_t>(b, static_cast<std::uint32_t>(s.size()));
  b += s;
}

/// Map<string, string>: uint32 byte length, then key and value strings in key order.
void putStringMap(std::string& b, const std::map<std::string, std::string>& m) {
  std::string entries;
  for (const auto& [k, v] : m) {
    putString(entries, k);
    putString(entries, v);
  }
  putString(b, entries);
}

/// Map<uint16, uint64>: uint32 byte length, then the pairs in key order.
void putIdMap(std::string& b, const std::map<std::uint16_t, std::uint64_t>& m) {
  std::string entries;
  for (const auto& [k, v] : m) {
    put<std::uint16_t>(entries, k);
    put<std::uint64_t>(entries, v);
  }
  putString(b, entries);
}

/// A whole record: opcode, uint64 body length, body.
std::string recordBytes(std::uint8_t opcode, const std::string& body) {
  std::string r;
  r.reserve(kRecordPrefix + body.size());
  r.push_back(static_cast<char>(opcode));
  put<std::uint64_t>(r, body.size());
  r += body;
  return r;
}

}  // namespace

std::string McapWriterOptions::validate() const {
  if (chunk_size_bytes == 0) return "chunk_size_bytes must be > 0, got 0";
  return "";
}

std::uint32_t crc32(const std::string& data, std::uint32_t crc) {
  std::uint32_t c = ~crc;
  for (const char ch : data) c = kCrcTable[(c ^ static_cast<std::uint8_t>(ch)) & 0xFFU] ^ (c >> 8);
  return ~c;
}

McapWriter::McapWriter(std::ostream& out, const std::string& profile, const std::string& library,
                       const McapWriterOptions& options)
    : out_(out), options_(options) {
  const std::string why = options_.validate();
  if (!why.empty()) throw std::invalid_argument("McapWriterOptions: " + why);
  writeRaw(std::string(kMagic, sizeof(kMagic)));
  std::string body;
  putString(body, profile);
  putString(body, library);
  emit(kOpHeader, body);
}

void McapWriter::writeRaw(const std::string& bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  position_ += bytes.size();
  crc_ = crc32(bytes, crc_);
}

void McapWriter::emit(std::uint8_t opcode, const std::string& body) {
  writeRaw(recordBytes(opcode, body));
}

void McapWriter::appendToChunk(std::uint8_t opcode, const std::string& body) {
  chunk_ += recordBytes(opcode, body);
}

std::string McapWriter::schemaBody(std::uint16_t id) const {
  const Schema& s = schemas_[id - 1];
  std::string body;
  put<std::uint16_t>(body, id);
  putString(body, s.name);
  putString(body, s.encoding);
  putString(body, s.data);
  return body;
}

std::string McapWriter::channelBody(std::uint16_t id) const {
  const Channel& c = channels_[id];
  std::string body;
  put<std::uint16_t>(body, id);
  put<std::uint16_t>(body, c.schema_id);
  putString(body, c.topic);
  putString(body, c.encoding);
  putStringMap(body, c.metadata);
  return body;
}

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding,
                                    const std::string& data) {
  if (finished_) throw std::invalid_argument("McapWriter::addSchema: the file is finished");
  schemas_.push_back({name, encoding, data});
  const auto id = static_cast<std::uint16_t>(schemas_.size());
  appendToChunk(kOpSchema, schemaBody(id));
  return id;
}

std::uint16_t McapWriter::addChannel(std::uint16_t schema_id, const std::string& topic,
                                     const std::string& message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  if (finished_ || schema_id > schemas_.size())
    throw std::invalid_argument("McapWriter::addChannel: unknown schema id " +
                                std::to_string(schema_id) + " or finished file");
  channels_.push_back({schema_id, topic, message_encoding, metadata});
  const auto id = static_cast<std::uint16_t>(channels_.size() - 1);
  appendToChunk(kOpChannel, channelBody(id));
  return id;
}

void McapWriter::writeMessage(std::uint16_t channel_id, std::uint64_t log_time_ns,
                              std::uint64_t publish_time_ns, const std::string& data) {
  if (finished_ || channel_id >= channels_.size())
    throw std::invalid_argument("McapWriter::writeMessage: unknown channel " +
                                std::to_string(channel_id) + " or finished file");
  std::string body;
  put<std::uint16_t>(body, channel_id);
  put<std::uint32_t>(body, sequences_[channel_id]++);
  put<std::uint64_t>(body, log_time_ns);
  put<std::uint64_t>(body, publish_time_ns);
  body += data;
  chunk_messages_[channel_id].emplace_back(log_time_ns, chunk_.size());
  appendToChunk(kOpMessage, body);
  ++counts_[channel_id];
  ++message_count_;
  first_time_ns_ = std::min(first_time_ns_, log_time_ns);
  last_time_ns_ = std::max(last_time_ns_, log_time_ns);
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  if (chunk_.size() >= options_.chunk_size_bytes) closeChunk();
}

void McapWriter::closeChunk() {
  if (chunk_.empty()) return;
  ChunkIndex index;
  const bool has_messages = !chunk_messages_.empty();
  index.start_ns = has_messages ? chunk_start_ns_ : 0;
  index.end_ns = has_messages ? chunk_end_ns_ : 0;
  index.records_size = chunk_.size();
  std::string body;
  put<std::uint64_t>(body, index.start_ns);
  put<std::uint64_t>(body, index.end_ns);
  put<std::uint64_t>(body, chunk_.size());  // uncompressed size
  put<std::uint32_t>(body, crc32(chunk_));
  putString(body, "");  // no compression
  put<std::uint64_t>(body, chunk_.size());
  body += chunk_;
  index.offset = position_;
  emit(kOpChunk, body);
  index.length = position_ - index.offset;

  const std::uint64_t indexes_start = position_;
  for (auto& [channel, entries] : chunk_messages_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string records;
    for (const auto& [time_ns, offset] : entries) {
      put<std::uint64_t>(records, time_ns);
      put<std::uint64_t>(records, offset);
    }
    std::string mi;
    put<std::uint16_t>(mi, channel);
    putString(mi, records);
    index.message_index_offsets[channel] = position_;
    emit(kOpMessageIndex, mi);
  }
  index.message_index_length = position_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));
  chunk_.clear();
  chunk_messages_.clear();
  chunk_start_ns_ = UINT64_MAX;
  chunk_end_ns_ = 0;
}

void McapWriter::writeMetadata(const std::string& name,
                               const std::map<std::string, std::string>& entries) {
  if (finished_) throw std::invalid_argument("McapWriter::writeMetadata: the file is finished");
  closeChunk();
  std::string body;
  putString(body, name);
  putStringMap(body, entries);
  MetadataIndex index;
  index.offset = position_;
  index.name = name;
  emit(kOpMetadata, body);
  index.length = position_ - index.offset;
  metadata_indexes_.push_back(std::move(index));
}

std::uint64_t McapWriter::messageCount(std::uint16_t channel_id) const {
  auto it = counts_.find(channel_id);
  return it == counts_.end() ? 0 : it->second;
}

void McapWriter::finish() {
  if (finished_) return;
  closeChunk();
  finished_ = true;
  std::string end;
  put<std::uint32_t>(end, crc_);  // CRC of magic, header and every data record before this one
  emit(kOpDataEnd, end);

  // The summary section: each group's records, then one summary offset per group.
  crc_ = 0;
  const std::uint64_t summary_start = position_;
  std::vector<std::pair<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>>> groups;
  const auto group = [&](std::uint8_t opcode, const auto& write_records) {
    const std::uint64_t start = position_;
    write_records();
    if (position_ > start) groups.push_back({opcode, {start, position_ - start}});
  };
  group(kOpSchema, [&] {
    for (std::uint16_t id = 1; id <= schemas_.size(); ++id) emit(kOpSchema, schemaBody(id));
  });
  group(kOpChannel, [&] {
    for (std::uint16_t id = 0; id < channels_.size(); ++id) emit(kOpChannel, channelBody(id));
  });
  group(kOpStatistics, [&] {
    std::string stats;
    put<std::uint64_t>(stats, message_count_);
    put<std::uint16_t>(stats, static_cast<std::uint16_t>(schemas_.size()));
    put<std::uint32_t>(stats, static_cast<std::uint32_t>(channels_.size()));
    put<std::uint32_t>(stats, 0);  // attachments
    put<std::uint32_t>(stats, static_cast<std::uint32_t>(metadata_indexes_.size()));
    put<std::uint32_t>(stats, static_cast<std::uint32_t>(chunk_indexes_.size()));
    put<std::uint64_t>(stats, message_count_ ? first_time_ns_ : 0);
    put<std::uint64_t>(stats, last_time_ns_);
    putIdMap(stats, counts_);
    emit(kOpStatistics, stats);
  });
  group(kOpMetadataIndex, [&] {
    for (const MetadataIndex& m : metadata_indexes_) {
      std::string body;
      put<std::uint64_t>(body, m.offset);
      put<std::uint64_t>(body, m.length);
      putString(body, m.name);
      emit(kOpMetadataIndex, body);
    }
  });
  group(kOpChunkIndex, [&] {
    for (const ChunkIndex& c : chunk_indexes_) {
      std::string body;
      put<std::uint64_t>(body, c.start_ns);
      put<std::uint64_t>(body, c.end_ns);
      put<std::uint64_t>(body, c.offset);
      put<std::uint64_t>(body, c.length);
      putIdMap(body, c.message_index_offsets);
      put<std::uint64_t>(body, c.message_index_length);
      putString(body, "");
      put<std::uint64_t>(body, c.records_size);  // compressed size = uncompressed: no compression
      put<std::uint64_t>(body, c.records_size);
      emit(kOpChunkIndex, body);
    }
  });
  const std::uint64_t summary_offset_start = position_;
  for (const auto& [opcode, range] : groups) {
    std::string body;
    put<std::uint8_t>(body, opcode);
    put<std::uint64_t>(body, range.first);
    put<std::uint64_t>(body, range.second);
    emit(kOpSummaryOffset, body);
  }

  // The footer's CRC covers the summary, the summary offsets and the footer up to the CRC.
  std::string footer;
  footer.push_back(static_cast<char>(kOpFooter));
  put<std::uint64_t>(footer, 8 + 8 + 4);
  put<std::uint64_t>(footer, summary_start);
  put<std::uint64_t>(footer, summary_offset_start);
  put<std::uint32_t>(footer, crc32(footer, crc_));
  writeRaw(footer);
  writeRaw(std::string(kMagic, sizeof(kMagic)));
  out_.flush();
}

}  // namespace swarm::report
