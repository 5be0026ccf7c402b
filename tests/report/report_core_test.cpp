/// Unit tests of the report's own MCAP writer (record layout, indexes and CRCs, read back by a
/// minimal walker here; the full independent check is check_mcap.mjs with @mcap/core) and of
/// the voxel downsampling and vehicle colours the page and the export share.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "swarm/report/mcap_writer.h"
#include "swarm/report/report_data.h"

namespace {

using swarm::Vec3;
using swarm::report::McapWriter;
using swarm::report::McapWriterOptions;

template <typename T>
T le(const std::string& b, std::size_t at) {
  T v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i)
    v |= static_cast<T>(static_cast<std::uint8_t>(b.at(at + i))) << (8 * i);
  return v;
}

/// One record of a file: where it starts, its opcode and its body.
struct Record {
  std::size_t offset = 0;
  std::uint8_t opcode = 0;
  std::string body;
};

/// The records between the opening and the closing magic.
std::vector<Record> records(const std::string& file) {
  std::vector<Record> out;
  std::size_t at = 8;
  while (at + 9 <= file.size() - 8) {
    Record r;
    r.offset = at;
    r.opcode = static_cast<std::uint8_t>(file[at]);
    const auto len = le<std::uint64_t>(file, at + 1);
    r.body = file.substr(at + 9, len);
    out.push_back(r);
    at += 9 + len;
  }
  EXPECT_EQ(at, file.size() - 8) << "records do not end at the closing magic";
  return out;
}

std::string smallFile(std::uint64_t chunk_size_bytes) {
  std::ostringstream out(std::ios::binary);
  McapWriterOptions options;
  options.chunk_size_bytes = chunk_size_bytes;
  McapWriter w(out, "", "test", options);
  const auto schema = w.addSchema("s", "jsonschema", "{}");
  const auto a = w.addChannel(schema, "/a", "json");
  const auto b = w.addChannel(schema, "/b", "json");
  for (int i = 0; i < 10; ++i) w.writeMessage(i % 2 ? b : a, 1000 + i, 1000 + i, "{\"i\":1}");
  w.writeMetadata("run", {{"k", "v"}});
  w.finish();
  EXPECT_EQ(w.messageCount(a), 5u);
  EXPECT_EQ(w.messageCount(b), 5u);
  return out.str();
}

TEST(McapWriter, Crc32IsTheStandardOneAndContinues) {
  EXPECT_EQ(swarm::report::crc32("123456789"), 0xCBF43926U);
  EXPECT_EQ(swarm::report::crc32("6789", swarm::report::crc32("12345")), 0xCBF43926U);
  EXPECT_EQ(swarm::report::crc32(""), 0U);
}

TEST(McapWriter, ChunksIndexesAndCrcsAreConsistent) {
  const std::string file = smallFile(64);  // a chunk per message or two
  ASSERT_EQ(file.substr(0, 8), std::string("\x89MCAP0\r\n", 8));
  ASSERT_EQ(file.substr(file.size() - 8), std::string("\x89MCAP0\r\n", 8));
  const std::vector<Record> recs = records(file);
  ASSERT_FALSE(recs.empty());
  EXPECT_EQ(recs.front().opcode, 0x01);
  EXPECT_EQ(recs.back().opcode, 0x02);

  std::map<std::size_t, const Record*> at;
  for (const Record& r : recs) at[r.offset] = &r;
  int chunks = 0;
  std::size_t data_end = 0;
  for (const Record& r : recs) {
    if (r.opcode == 0x06) {
      ++chunks;
      const auto size = le<std::uint64_t>(r.body, 16);
      const auto crc = le<std::uint32_t>(r.body, 24);
      const auto compression_len = le<std::uint32_t>(r.body, 28);
      EXPECT_EQ(compression_len, 0u);
      const auto records_len = le<std::uint64_t>(r.body, 32);
      ASSERT_EQ(records_len, size);
      EXPECT_EQ(crc, swarm::report::crc32(r.body.substr(40, records_len)));
    }
    if (r.opcode == 0x0F) {
      data_end = r.offset;
      EXPECT_EQ(le<std::uint32_t>(r.body, 0), swarm::report::crc32(file.substr(0, r.offset)));
    }
    if (r.opcode == 0x08) {  // chunk index: its chunk and message indexes are where it says
      const auto chunk_offset = le<std::uint64_t>(r.body, 16);
      ASSERT_TRUE(at.count(chunk_offset));
      EXPECT_EQ(at[chunk_offset]->opcode, 0x06);
      const auto map_len = le<std::uint32_t>(r.body, 32);
      for (std::size_t k = 0; k < map_len; k += 10) {
        const auto mi = le<std::uint64_t>(r.body, 36 + k + 2);
        ASSERT_TRUE(at.count(mi));
        EXPECT_EQ(at[mi]->opcode, 0x07);
      }
    }
  }
  EXPECT_GT(chunks, 1);
  ASSERT_GT(data_end, 0u);
  const Record& footer = recs.back();
  const auto summary_start = le<std::uint64_t>(footer.body, 0);
  EXPECT_EQ(summary_start, data_end + 13);
  EXPECT_EQ(
      le<std::uint32_t>(footer.body, 16),
      swarm::report::crc32(file.substr(summary_start, footer.offset + 1 + 8 + 16 - summary_start)));
}

TEST(McapWriter, MisuseThrows) {
  std::ostringstream out(std::ios::binary);
  McapWriterOptions bad;
  bad.chunk_size_bytes = 0;
  EXPECT_THROW(McapWriter(out, "", "t", bad), std::invalid_argument);
  McapWriter w(out, "", "t");
  EXPECT_THROW(w.addChannel(3, "/x", "json"), std::invalid_argument);
  EXPECT_THROW(w.writeMessage(0, 0, 0, "{}"), std::invalid_argument);
  w.finish();
  EXPECT_THROW(w.addSchema("s", "jsonschema", "{}"), std::invalid_argument);
}

TEST(ReportData, VoxelDownsampleKeepsOneCentrePerCellAndCoarsensToTheCap) {
  std::vector<Vec3> points;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k)
        points.emplace_back(0.1 * i + 0.05, 0.1 * j + 0.05, 0.1 * k + 0.05);
  const auto fine = swarm::report::voxelDownsample(points, 0.5, 100);
  EXPECT_EQ(fine.input, 1000u);
  EXPECT_DOUBLE_EQ(fine.voxel_m, 0.5);
  ASSERT_EQ(fine.points.size(), 8u);
  EXPECT_TRUE(fine.points.front().isApprox(Vec3(0.25, 0.25, 0.25)));
  const auto capped = swarm::report::voxelDownsample(points, 0.5, 4);
  EXPECT_DOUBLE_EQ(capped.voxel_m, 1.0);
  ASSERT_EQ(capped.points.size(), 1u);
  EXPECT_TRUE(capped.points.front().isApprox(Vec3(0.5, 0.5, 0.5)));
  EXPECT_TRUE(swarm::report::voxelDownsample({}, 0.5, 4).points.empty());
}

TEST(ReportData, VoxelDownsampleDrawsTheWallsAroundFreeSpaceOfAFilledMap) {
  // A solid 5 × 5 × 5 block of 1 m cells with a free tunnel along x through its middle.
  std::vector<Vec3> points;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k)
        if (j != 2 || k != 2) points.emplace_back(i + 0.5, j + 0.5, k + 0.5);
  const auto walls = swarm::report::voxelDownsample(points, 1.0, 1000);
  EXPECT_EQ(walls.input, 120u);
  ASSERT_EQ(walls.points.size(), 20u);  // the four cells around each of the tunnel's five
  for (const Vec3& p : walls.points) {
    EXPECT_DOUBLE_EQ(std::abs(p.y() - 2.5) + std::abs(p.z() - 2.5), 1.0);
  }
}

TEST(ReportData, VehicleColoursFollowTheIdAndDiffer) {
  EXPECT_EQ(swarm::report::cssColor(swarm::report::vehicleColor(3)),
            swarm::report::cssColor(swarm::report::vehicleColor(3)));
  EXPECT_NE(swarm::report::cssColor(swarm::report::vehicleColor(1)),
            swarm::report::cssColor(swarm::report::vehicleColor(2)));
  // Hue 0 at saturation 0.7, lightness 0.45: rgb(0.765, 0.135, 0.135).
  EXPECT_EQ(swarm::report::cssColor(swarm::report::vehicleColor(0)), "#c32222");
}

}  // namespace

TEST(ReportData, KnotComparisonCutsTheFinalKnotsAndMarksMatches) {
  swarm::report::Recording rec;
  const auto revision = [](int vehicle, int rev, std::vector<double> knots) {
    swarm::report::TrajectoryRevision t;
    t.vehicle = vehicle;
    t.revision = rev;
    t.knots = std::move(knots);
    return t;
  };
  const double h = 10.0 / 13.0;
  rec.trajectories.push_back(revision(1, 0, {0, 0, 0, 0, h, 2 * h, 10, 10, 10, 10}));
  rec.trajectories.push_back(revision(2, 0, {0, 0, 0, 0, h, 2 * h, 10, 10, 10, 10}));
  rec.trajectories.push_back(
      revision(2, 1, {0, 0, 0, 0, h + 0.5, 2 * h + 0.5, 10.5, 10.5, 10.5, 10.5}));
  swarm::config::ReferenceKnots ref;
  ref.source = "thesis Table 4-1";
  ref.decimals = 3;
  ref.knots = {{swarm::VehicleId(1), {0, 0, 0, 0, 0.769, 1.538, 10, 10, 10, 10}},
               {swarm::VehicleId(2), {0, 0, 0, 0, 0.769, 1.538, 10, 10, 10, 10}},
               {swarm::VehicleId(3), {0, 0, 0, 0, 10, 10, 10, 10}}};
  const nlohmann::json t = swarm::report::knotComparison(rec, ref);
  EXPECT_EQ(t["source"], "thesis Table 4-1");
  EXPECT_EQ(t["decimals"], 3);
  ASSERT_EQ(t["vehicles"].size(), 3u);
  // Vehicle 1: cut (0.7692 → 0.769, 1.5384 → 1.538), matched.
  EXPECT_TRUE(t["vehicles"][0]["match"].get<bool>());
  EXPECT_DOUBLE_EQ(t["vehicles"][0]["ours"][4].get<double>(), 0.769);
  EXPECT_DOUBLE_EQ(t["vehicles"][0]["ours"][5].get<double>(), 1.538);
  // Vehicle 2: its final revision (shifted by 0.5) is compared, and differs.
  EXPECT_EQ(t["vehicles"][1]["revision"], 1);
  EXPECT_DOUBLE_EQ(t["vehicles"][1]["ours"][4].get<double>(), 1.269);
  EXPECT_FALSE(t["vehicles"][1]["match"].get<bool>());
  // Vehicle 3: no revision in the recording.
  EXPECT_TRUE(t["vehicles"][2]["ours"].is_null());
  EXPECT_FALSE(t["vehicles"][2]["match"].get<bool>());
}
