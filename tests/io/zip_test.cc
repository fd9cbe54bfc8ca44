// The KMZ archive code through libzip (io/zip_writer.h, io/zip_reader.h): reproducible stored
// archives, and the refusals of the reader, on archives edited at the byte offsets of the ZIP
// specification (APPNOTE 4.3.7 local header: flags at 6, method at 8, time at 10, date at 12;
// 4.3.12 central header: flags at 8, method at 10; 4.3.16 end record: directory offset at 16).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "input_error_test.h"
#include "io/zip_reader.h"
#include "io/zip_writer.h"

namespace vantage::io {
namespace {

using test_support::inputErrorOf;

std::uint32_t get16(const std::string& s, std::size_t at) {
  return static_cast<unsigned char>(s[at]) | (static_cast<unsigned char>(s[at + 1]) << 8);
}
void put16(std::string& s, std::size_t at, std::uint32_t v) {
  s[at] = static_cast<char>(v & 0xff);
  s[at + 1] = static_cast<char>(v >> 8);
}
// The offset of the (first) central directory header: the end record's field at 16.
std::size_t centralAt(const std::string& zip) {
  const std::size_t end = zip.size() - 22;
  return get16(zip, end + 16) | (get16(zip, end + 18) << 16);
}

const std::vector<std::pair<std::string, std::string>> kEntries = {{"wpmz/template.kml", "<kml>template</kml>"},
                                                                   {"wpmz/waylines.wpml", "<kml>waylines</kml>"}};

TEST(Zip, StoredArchiveIsReproducibleAndReadsBack) {
  const std::string zip = zipStored(kEntries);
  EXPECT_EQ(zipStored(kEntries), zip);
  EXPECT_EQ(zipMemberNames(zip, "a.kmz"), (std::vector<std::string>{"wpmz/template.kml", "wpmz/waylines.wpml"}));
  EXPECT_EQ(zipMember(zip, "wpmz/waylines.wpml", "a.kmz"), "<kml>waylines</kml>");
  // The first local header: stored (method 0), 00:00 on 1980-01-01 (DOS date (0 << 9) | (1 << 5)
  // | 1 = 33), the name right after the 30 bytes, then the content.
  EXPECT_EQ(get16(zip, 8), 0u);
  EXPECT_EQ(get16(zip, 10), 0u);
  EXPECT_EQ(get16(zip, 12), 33u);
  EXPECT_EQ(zip.substr(30, 17), "wpmz/template.kml");
  EXPECT_EQ(zip.substr(47, 19), "<kml>template</kml>");
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);  // zlib's CRC-32, the check value
  // No members: the 22-byte end record alone.
  const std::string empty = zipStored({});
  EXPECT_EQ(empty, std::string("PK\x05\x06", 4) + std::string(18, '\0'));
  EXPECT_TRUE(zipMemberNames(empty, "e.kmz").empty());
}

TEST(Zip, ANameGivenTwiceIsRefused) {
  EXPECT_EQ(inputErrorOf([] { zipStored({{"a.kml", "x"}, {"a.kml", "y"}}); }),
            "zip entry a.kml: cannot add it (a name given twice?) (File already exists)");
}

TEST(Zip, ReaderRefusalsNameTheArchiveAndTheMember) {
  const std::string zip = zipStored(kEntries);
  EXPECT_EQ(inputErrorOf([&] { zipMember(zip, "doc.kml", "a.kmz"); }), "a.kmz: the archive has no member doc.kml");
  // Encrypted (general purpose flag bit 0, in both headers).
  std::string encrypted = zip;
  put16(encrypted, 6, 1);
  put16(encrypted, centralAt(zip) + 8, 1);
  EXPECT_EQ(inputErrorOf([&] { zipMember(encrypted, "wpmz/template.kml", "a.kmz"); }),
            "a.kmz: member wpmz/template.kml is encrypted");
  // Method 12 (bzip2).
  std::string bzip2 = zip;
  put16(bzip2, 8, 12);
  put16(bzip2, centralAt(zip) + 10, 12);
  EXPECT_EQ(inputErrorOf([&] { zipMember(bzip2, "wpmz/template.kml", "a.kmz"); }),
            "a.kmz: member wpmz/template.kml uses compression method 12 (only stored and deflated members can be read)");
  // Bytes that are no archive, and an archive cut before its end record.
  EXPECT_EQ(inputErrorOf([] { zipMemberNames("PK", "t.kmz"); }),
            "t.kmz: not a ZIP archive, or a truncated one (no end of central directory record)");
  EXPECT_EQ(inputErrorOf([&] { zipMemberNames(zip.substr(0, zip.size() - 10), "c.kmz"); }),
            "c.kmz: not a ZIP archive, or a truncated one (no end of central directory record)");
}

}  // namespace
}  // namespace vantage::io
