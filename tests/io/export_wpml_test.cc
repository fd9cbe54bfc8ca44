#include "io/export_wpml.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include <gtest/gtest.h>

#include "export_test_plan.h"
#include "io/zip_writer.h"

namespace vantage::io {
namespace {

std::uint32_t get16(const std::string& s, std::size_t at) {
  return static_cast<unsigned char>(s[at]) | (static_cast<unsigned char>(s[at + 1]) << 8);
}
std::uint32_t get32(const std::string& s, std::size_t at) { return get16(s, at) | (get16(s, at + 2) << 16); }

// Bit-by-bit CRC-32, independent of the table-driven one under test.
std::uint32_t slowCrc32(const std::string& data) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char byte : data) {
    crc ^= byte;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

// A tiny ZIP reader for stored entries: walks the central directory from the end record.
std::map<std::string, std::string> readStoredZip(const std::string& zip) {
  std::map<std::string, std::string> out;
  const std::size_t eocd = zip.size() - 22;
  EXPECT_EQ(get32(zip, eocd), 0x06054b50u);
  const std::uint32_t entries = get16(zip, eocd + 10);
  std::size_t at = get32(zip, eocd + 16);
  for (std::uint32_t e = 0; e < entries; ++e) {
    EXPECT_EQ(get32(zip, at), 0x02014b50u);
    EXPECT_EQ(get16(zip, at + 10), 0u);  // stored
    const std::uint32_t crc = get32(zip, at + 16);
    const std::uint32_t size = get32(zip, at + 24);
    const std::uint32_t name_len = get16(zip, at + 28);
    const std::uint32_t extra_len = get16(zip, at + 30);
    const std::uint32_t comment_len = get16(zip, at + 32);
    const std::uint32_t local = get32(zip, at + 42);
    const std::string name = zip.substr(at + 46, name_len);
    EXPECT_EQ(get32(zip, local), 0x04034b50u);
    const std::size_t data = local + 30 + get16(zip, local + 26) + get16(zip, local + 28);
    const std::string content = zip.substr(data, size);
    EXPECT_EQ(slowCrc32(content), crc) << name;
    out[name] = content;
    at += 46 + name_len + extra_len + comment_len;
  }
  return out;
}

std::set<std::string> elementNames(const std::string& xml) {
  std::set<std::string> names;
  const std::regex tag("<([A-Za-z_][A-Za-z0-9_.:-]*)");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tag); it != std::sregex_iterator(); ++it)
    names.insert((*it)[1]);
  return names;
}

std::string unzipMember(const std::string& zip, const std::string& member) {
  const std::string cmd = "unzip -p '" + zip + "' '" + member + "'";
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}

bool haveUnzip() { return std::system("command -v unzip > /dev/null 2>&1") == 0; }

TEST(ZipWriter, Crc32KnownValue) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);  // the CRC-32 check value
  EXPECT_EQ(crc32(""), 0u);
  const std::string text = "KMZ\n\0binary\xff"; 
  EXPECT_EQ(crc32(text), slowCrc32(text));
}

TEST(ExportWpml, KmzHoldsTemplateAndWaylinesLikeSeed) {
  const std::string kmz = wpmlKmz(test::squarePlan());
  const std::map<std::string, std::string> files = readStoredZip(kmz);
  ASSERT_EQ(files.size(), 2u);
  ASSERT_TRUE(files.count("wpmz/template.kml"));
  ASSERT_TRUE(files.count("wpmz/waylines.wpml"));
  if (!haveUnzip()) GTEST_SKIP() << "unzip not installed: cannot read the deflated Seed.kmz";
  const std::string seed = test::formatsDir() + "/dji_wpml/Seed.kmz";
  const std::string dir = test::tempDir("wpml");
  std::ofstream(dir + "/mission.kmz", std::ios::binary) << kmz;
  EXPECT_EQ(std::system(("unzip -tq '" + dir + "/mission.kmz' > /dev/null").c_str()), 0);
  for (const char* member : {"wpmz/template.kml", "wpmz/waylines.wpml"}) {
    const std::string theirs = unzipMember(seed, member);
    ASSERT_FALSE(theirs.empty()) << member;
    EXPECT_EQ(unzipMember(dir + "/mission.kmz", member), files.at(member));
    const std::set<std::string> ours = elementNames(files.at(member));
    for (const std::string& name : elementNames(theirs))
      EXPECT_TRUE(ours.count(name)) << member << " lacks <" << name << ">";
    EXPECT_NE(files.at(member).find("xmlns:wpml=\"http://www.dji.com/wpmz/1.0.6\""), std::string::npos);
  }
}

TEST(ExportWpml, PerWaypointHeadingGimbalAndPhoto) {
  const std::string waylines = wpmlWaylines(test::squarePlan());
  std::size_t placemarks = 0;
  for (std::size_t p = waylines.find("<Placemark>"); p != std::string::npos;
       p = waylines.find("<Placemark>", p + 1))
    ++placemarks;
  EXPECT_EQ(placemarks, 9u);  // take-off + 8 views; the landing is finishAction goHome
  // First view looks west: compass 270 = -90 in (-180, 180].
  EXPECT_NE(waylines.find("<wpml:waypointHeadingAngle>-90</wpml:waypointHeadingAngle>"),
            std::string::npos);
  EXPECT_NE(waylines.find("<wpml:waypointGimbalPitchAngle>-30</wpml:waypointGimbalPitchAngle>"),
            std::string::npos);
  EXPECT_NE(waylines.find("<wpml:executeHeight>20</wpml:executeHeight>"), std::string::npos);
  std::size_t photos = 0;
  for (std::size_t p = waylines.find("takePhoto"); p != std::string::npos;
       p = waylines.find("takePhoto", p + 1))
    ++photos;
  EXPECT_EQ(photos, 8u);
}

// Both files carry each waypoint's timing as an XML comment inside its Placemark (the square
// plan's first view: ETA 5 s, home 11.180 s away, margin 1183.820 s; see export_qgc_test.cc).
TEST(ExportWpml, PlacemarksCarryTheWaypointTimingAsComments) {
  const mission::MissionPlan plan = test::squarePlan();
  for (const std::string& kml : {wpmlTemplateKml(plan), wpmlWaylines(plan)}) {
    EXPECT_NE(kml.find("<Placemark>\n        <!-- vantage: view, eta_s 5.000, time_home_s 11.180, margin_s "
                       "1183.820 -->\n        <Point>"),
              std::string::npos);
    std::size_t comments = 0;
    for (std::size_t p = kml.find("<!-- vantage: "); p != std::string::npos; p = kml.find("<!-- vantage: ", p + 1))
      ++comments;
    EXPECT_EQ(comments, 9u);  // one per Placemark
  }
}

}  // namespace
}  // namespace vantage::io
