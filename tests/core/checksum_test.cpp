// zoo/checksum.h: the CRC trailer of binary files and the "crc32" member of
// JSON objects catch every single flipped bit and leave legacy files alone.
#include <gtest/gtest.h>

#include <zoo/checksum.h>
#include <zoo/json.h>

#include "test_util.h"

using zoo::test::error_of;

TEST(Checksum, TrailerCatchesEveryFlippedBit) {
  const std::string payload = std::string("PK\x03\x04 any bytes \0 at all", 24);
  const std::string sealed = zoo::with_crc_trailer(payload);
  ASSERT_EQ(sealed.size(), payload.size() + 20);
  bool checked = false;
  EXPECT_EQ(zoo::without_crc_trailer(sealed, "f.pt", &checked), payload);
  EXPECT_TRUE(checked);
  // Every bit of the payload and of the stored digits.
  for (std::size_t i = 0; i < sealed.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::string flipped = sealed;
      flipped[i] = static_cast<char>(flipped[i] ^ (1 << bit));
      bool had = false;
      std::string e = error_of([&] { zoo::without_crc_trailer(flipped, "f.pt", &had); });
      // A flip in the tag or the digits' shape makes it "no trailer": then
      // the bytes read include the damaged trailer, never the payload alone.
      if (e == "(no error)") {
        EXPECT_FALSE(had) << i << " " << bit;
        EXPECT_EQ(zoo::without_crc_trailer(flipped, "f.pt"), flipped);
        EXPECT_GE(i, payload.size()) << bit;
      } else {
        EXPECT_EQ(e.rfind("f.pt: damaged: its checksum does not match its contents", 0), 0u) << e;
      }
    }
  }
  // No trailer (a file from before checksums, or one too short): as it is.
  EXPECT_EQ(zoo::without_crc_trailer(payload, "f.pt", &checked), payload);
  EXPECT_FALSE(checked);
  EXPECT_EQ(zoo::without_crc_trailer("", "f.pt", &checked), "");
}

TEST(Checksum, JsonMemberKeepsTheFileJsonAndCatchesAFlippedDigit) {
  const std::string object = R"({"model":"rhino","rmse":[0.51,1.25],"windows":2545})";
  const std::string sealed = zoo::with_json_crc(object + "\n");
  EXPECT_EQ(sealed.back(), '\n');
  const zoo::JsonValue v = zoo::parse_checksummed_json(sealed, "metrics.json");
  EXPECT_EQ(v.at("windows", "m").number, 2545);
  EXPECT_EQ(v.at("crc32", "m").string.size(), 8u);
  EXPECT_TRUE(zoo::check_json_crc(sealed, "metrics.json"));
  std::string flipped = sealed;
  flipped[flipped.find("0.51") + 3] = '2';  // 0.51 -> 0.52: still JSON, another number
  EXPECT_EQ(error_of([&] {
              zoo::parse_checksummed_json(flipped, "runs/a/metrics.json");
            }).rfind("runs/a/metrics.json: damaged: its checksum does not match", 0),
            0u);
  // Without the member (written before checksums): parsed unchecked.
  EXPECT_FALSE(zoo::check_json_crc(object, "m"));
  EXPECT_EQ(zoo::parse_checksummed_json(object, "m").at("model", "m").string, "rhino");
  // A cut file is not JSON: the parser names it.
  EXPECT_NE(error_of([&] {
              zoo::parse_checksummed_json(sealed.substr(0, 30), "m.json");
            }).find("m.json: offset"),
            std::string::npos);
  // The empty object, and text that is not an object.
  EXPECT_TRUE(zoo::check_json_crc(zoo::with_json_crc("{}"), "m"));
  EXPECT_EQ(zoo::parse_checksummed_json(zoo::with_json_crc("{}"), "m").object.size(), 1u);
  EXPECT_NE(error_of([&] { zoo::with_json_crc("[1, 2]"); }), "(no error)");
}
