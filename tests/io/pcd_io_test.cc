#include "io/pcd_io.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "io/atomic_file.h"
#include "temp_dir_test.h"

namespace vantage::io {
namespace {

namespace fs = std::filesystem;

// Bytes written as hex pairs, "00 00 80 3F" (little-endian 1.0f). Floats used below:
//   1.0f 00 00 80 3F   2.0f 00 00 00 40   3.0f 00 00 40 40   4.0f 00 00 80 40
//   0.5f 00 00 00 3F  -1.0f 00 00 80 BF   NaN  00 00 C0 7F   0.0f 00 00 00 00
std::string hex(const std::string& pairs) {
  std::string out;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (pairs[i] == ' ') continue;
    out.push_back(static_cast<char>(std::strtol(pairs.substr(i, 2).c_str(), nullptr, 16)));
    ++i;
  }
  return out;
}

// The first four header lines of a plain float x y z cloud.
const std::string kXyzFloat = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";

class PcdIoTest : public test_support::TempDirTest {
 protected:
  // Reading `content` throws InputError with exactly "<path>: <message>".
  void expectError(const std::string& content, const std::string& message) {
    const std::string path = write("bad.pcd", content);
    try {
      readPointCloudPcd(path);
      ADD_FAILURE() << "no error, expected: " << message;
    } catch (const InputError& e) {
      EXPECT_STREQ(e.what(), (path + ": " + message).c_str());
    }
  }
};

void expectPoint(const Eigen::Vector3f& p, double x, double y, double z) {
  EXPECT_NEAR(p.x(), x, 1e-6);
  EXPECT_NEAR(p.y(), y, 1e-6);
  EXPECT_NEAR(p.z(), z, 1e-6);
}

// The cloud has exactly these points, in this order.
void expectPoints(const PointCloudFrame& cloud, const std::vector<Eigen::Vector3d>& expected) {
  ASSERT_EQ(cloud.points_m.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k)
    expectPoint(cloud.points_m[k], expected[k].x(), expected[k].y(), expected[k].z());
}

TEST_F(PcdIoTest, AsciiWithViewpointTranslationSkipsRgb) {
  const std::string path = write("scan.pcd",
                                 "# .PCD v0.7 - Point Cloud Data file format\n"
                                 "VERSION 0.7\n"
                                 "FIELDS x y z rgb\n"
                                 "SIZE 4 4 4 4\n"
                                 "TYPE F F F U\n"
                                 "COUNT 1 1 1 1\n"
                                 "WIDTH 3\n"
                                 "HEIGHT 1\n"
                                 "VIEWPOINT 1 2 3 1 0 0 0\n"
                                 "POINTS 3\n"
                                 "DATA ascii\n"
                                 "0 0 0 4278190335\n"
                                 "1.5 -2 0.25 255\n"
                                 "-1 4 10 65280\n");
  const PointCloudFrame cloud = readPointCloudPcd(path);
  EXPECT_EQ(cloud.origin_m, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(cloud.max_range_m, 20.0);  // the PointCloudFrame default
  expectPoints(cloud, {{1, 2, 3}, {2.5, 0, 3.25}, {0, 6, 13}});
}

TEST_F(PcdIoTest, YawViewpointRotatesPoints) {
  // qw = cos 45 deg, qz = sin 45 deg: 90 deg about z, x -> y, y -> -x. VERSION written ".7",
  // no COUNT line, blank lines and tabs tolerated, NaN point dropped.
  const std::string path = write("yaw.pcd",
                                 "VERSION .7\n"
                                 "FIELDS x y z\n"
                                 "SIZE 4 4 4\n"
                                 "TYPE F F F\n"
                                 "WIDTH 4\n"
                                 "HEIGHT 1\n"
                                 "VIEWPOINT 10 20 30 0.70710678 0 0 0.70710678\n"
                                 "POINTS 4\n"
                                 "DATA ascii\n"
                                 "1 0 0\n"
                                 "0\t1 0\n"
                                 "\n"
                                 "nan nan nan\n"
                                 "0 0 2\n");
  const PointCloudFrame cloud = readPointCloudPcd(path);
  EXPECT_EQ(cloud.origin_m, Eigen::Vector3d(10, 20, 30));
  expectPoints(cloud, {{10, 21, 30}, {9, 20, 30}, {10, 20, 32}});
}

TEST_F(PcdIoTest, QuaternionWithinToleranceIsNormalised) {
  // |q| = 1.0005: accepted and normalised, so the point is not scaled.
  const std::string path =
      write("q.pcd", kXyzFloat +
                         "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1.0005 0 0 0\nPOINTS 1\n"
                         "DATA ascii\n2 0 0\n");
  const PointCloudFrame cloud = readPointCloudPcd(path);
  expectPoints(cloud, {{2, 0, 0}});
}

TEST_F(PcdIoTest, BinaryWithIntensityDropsNaN) {
  // 13 bytes a point: x y z float, intensity uchar.
  const std::string path =
      write("binary.pcd",
            "VERSION 0.7\n"
            "FIELDS x y z intensity\n"
            "SIZE 4 4 4 1\n"
            "TYPE F F F U\n"
            "COUNT 1 1 1 1\n"
            "WIDTH 3\n"
            "HEIGHT 1\n"
            "POINTS 3\n"
            "DATA binary\n" +
                hex("00 00 80 3F  00 00 00 40  00 00 40 40  07"     // (1, 2, 3), 7
                    "00 00 C0 7F  00 00 00 00  00 00 00 00  09"     // (NaN, 0, 0), 9
                    "00 00 80 BF  00 00 00 3F  00 00 80 40  FF"));  // (-1, 0.5, 4), 255
  const PointCloudFrame cloud = readPointCloudPcd(path);
  EXPECT_EQ(cloud.origin_m, Eigen::Vector3d::Zero());  // no VIEWPOINT
  expectPoints(cloud, {{1, 2, 3}, {-1, 0.5, 4}});
}

TEST_F(PcdIoTest, BinaryDoublesOrganised) {
  // An organised 1 x 2 cloud of doubles (SIZE 8) after a padding field of 2 bytes.
  const std::string path = write("double.pcd",
                                 "VERSION 0.7\n"
                                 "FIELDS _ x y z\n"
                                 "SIZE 1 8 8 8\n"
                                 "TYPE U F F F\n"
                                 "COUNT 2 1 1 1\n"
                                 "WIDTH 1\n"
                                 "HEIGHT 2\n"
                                 "POINTS 2\n"
                                 "DATA binary\n" +
                                     hex("AA BB  00 00 00 00 00 00 F0 3F  00 00 00 00 00 00 00 40"
                                         "       00 00 00 00 00 00 08 40"  // (1, 2, 3)
                                         "CC DD  00 00 00 00 00 00 04 C0  00 00 00 00 00 00 F0 3F"
                                         "       00 00 00 00 00 00 00 40"));  // (-2.5, 1, 2)
  const PointCloudFrame cloud = readPointCloudPcd(path);
  expectPoints(cloud, {{1, 2, 3}, {-2.5, 1, 2}});
}

TEST_F(PcdIoTest, BinaryCompressedLiterals) {
  // Two points (1, 2, 3) and (-1, 0.5, 4), field-major: x block, y block, z block, 24 bytes,
  // as two LZF literal runs of 12 bytes (control byte 0x0B = 11: 12 literals): 26 bytes.
  const std::string path =
      write("literal.pcd", kXyzFloat + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary_compressed\n" +
                               hex("1A 00 00 00  18 00 00 00"  // 26 compressed, 24 raw
                                   "0B  00 00 80 3F  00 00 80 BF  00 00 00 40"
                                   "0B  00 00 00 3F  00 00 40 40  00 00 80 40"));
  const PointCloudFrame cloud = readPointCloudPcd(path);
  expectPoints(cloud, {{1, 2, 3}, {-1, 0.5, 4}});
}

TEST_F(PcdIoTest, BinaryCompressedBackReferences) {
  // Four points (1, 2, 3), (1, 2, 4), (1, 2, 0.5), (1, 2, -1): 48 raw bytes, 34 compressed.
  //   x block: literal 1.0f (03 + 4 bytes), then E0 03 03: length 7 + 3 + 2 = 12, offset 3 + 1 = 4
  //   y block: literal 2.0f, then C0 03: length 6 + 2 = 8, offset 4; 40 07: length 4, offset 8
  //   z block: one literal run of 16 bytes (0F)
  const std::string path =
      write("backref.pcd", kXyzFloat + "WIDTH 4\nHEIGHT 1\nPOINTS 4\nDATA binary_compressed\n" +
                               hex("22 00 00 00  30 00 00 00"  // 34 compressed, 48 raw
                                   "03 00 00 80 3F  E0 03 03"
                                   "03 00 00 00 40  C0 03  40 07"
                                   "0F 00 00 40 40  00 00 80 40  00 00 00 3F  00 00 80 BF"));
  const PointCloudFrame cloud = readPointCloudPcd(path);
  expectPoints(cloud, {{1, 2, 3}, {1, 2, 4}, {1, 2, 0.5}, {1, 2, -1}});
}

TEST_F(PcdIoTest, WriteReadRoundTrip) {
  PointCloudFrame cloud;
  cloud.origin_m = Eigen::Vector3d(1.5, -2.25, 10);
  cloud.max_range_m = 12.5;
  cloud.points_m = {{1.1f, 2.2f, 3.3f}, {-0.7f, 0.01f, 7.5f}, {0, 0, 0}, {1.5f, -2.25f, 10}};
  const std::string path = (dir_ / "round.pcd").string();
  writePointCloudPcd(path, cloud);
  const std::string text = readFile(path);
  EXPECT_EQ(
      text.substr(0, text.find("DATA binary\n") + 12),
      "# .PCD v0.7 - Point Cloud Data file format\n"
      "# vantage point cloud: points relative to VIEWPOINT, world frame local ENU metres, z up\n"
      "# max_range_m 12.5\n"
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4\nHEIGHT 1\n"
      "VIEWPOINT 1.5 -2.25 10 1 0 0 0\nPOINTS 4\nDATA binary\n");
  EXPECT_EQ(text.size(), text.find("DATA binary\n") + 12 + 4 * 12);
  const PointCloudFrame back = readPointCloudPcd(path);
  EXPECT_EQ(back.origin_m, cloud.origin_m);
  EXPECT_EQ(back.max_range_m, 12.5);
  ASSERT_EQ(back.points_m.size(), cloud.points_m.size());
  for (std::size_t i = 0; i < cloud.points_m.size(); ++i)
    EXPECT_LE((back.points_m[i] - cloud.points_m[i]).cast<double>().norm(), 1e-6) << "point " << i;
}

TEST_F(PcdIoTest, WriterRejectsNonFiniteOriginAndRange) {
  const std::string path = (dir_ / "out.pcd").string();
  PointCloudFrame cloud;
  cloud.origin_m.x() = std::nan("");
  try {
    writePointCloudPcd(path, cloud);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), (path + ": the cloud's origin is not finite").c_str());
  }
  cloud.origin_m.x() = 0;
  cloud.max_range_m = -1;
  try {
    writePointCloudPcd(path, cloud);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 (path + ": the cloud's max_range_m is -1: must be a finite number > 0").c_str());
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(PcdIoTest, MaxRangeComment) {
  const std::string path =
      write("range.pcd",
            "# .PCD v0.7 - Point Cloud Data file format\n"
            "# max_range_m 15\n" +
                kXyzFloat + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  EXPECT_EQ(readPointCloudPcd(path).max_range_m, 15.0);
  expectError("# max_range_m -3\n" + kXyzFloat + "WIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA ascii\n",
              "line 1: comment \"# max_range_m\" needs one finite number > 0");
}

TEST_F(PcdIoTest, DataErrors) {
  // Header lines 1-4 from kXyzFloat, then WIDTH (5), HEIGHT (6), POINTS (7), DATA (8).
  expectError(kXyzFloat + "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n" + std::string(30, '\0'),
              "DATA binary: file ends after 2 of 3 points");
  expectError(kXyzFloat + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5\n",
              "line 10: DATA ascii: 2 values, expected 3");
  expectError(kXyzFloat + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n",
              "DATA ascii: file ends after 1 of 2 points");
  expectError(kXyzFloat + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n4 5 6\n",
              "line 10: DATA ascii: more points than POINTS 1");
  expectError(kXyzFloat + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 two 3\n",
              "line 9: DATA ascii: y \"two\" is not a number");
}

TEST_F(PcdIoTest, CompressedErrors) {
  // One point of x y z float: 12 raw bytes.
  const std::string head = kXyzFloat + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary_compressed\n";
  const std::string corrupt = "DATA binary_compressed: corrupt LZF data: ";
  expectError(
      head + hex("02 00 00 00  0C 00 00 00  20 00"),
      corrupt + "back-reference at compressed byte 0 points before the start of the output");
  expectError(head + hex("05 00 00 00  0C 00 00 00  03 00 00 80 3F"),
              corrupt + "decompresses to 4 bytes, expected 12");
  expectError(head + hex("0E 00 00 00  0C 00 00 00  0C 01 02 03 04 05 06 07 08 09 0A 0B 0C 0D"),
              corrupt + "literal run at compressed byte 0 overruns the uncompressed size 12");
  expectError(head + hex("08 00 00 00  0C 00 00 00  03 00 00 80 3F  E0 03 03"),
              corrupt + "back-reference at compressed byte 5 overruns the uncompressed size 12");
  expectError(head + hex("03 00 00 00  0C 00 00 00  03 00 00"),
              corrupt + "literal run at compressed byte 0 runs past the end of the stream");
  expectError(head + hex("06 00 00 00  0C 00 00 00  03 00 00 80 3F  20"),
              corrupt + "back-reference at compressed byte 5 runs past the end of the stream");
  expectError(
      head + hex("05 00 00 00  10 00 00 00  03 00 00 80 3F"),
      "DATA binary_compressed: uncompressed size 16 bytes, expected POINTS 1 x 12 bytes per point");
  expectError(head + hex("64 00 00 00  0C 00 00 00  03 00 00 80 3F"),
              "DATA binary_compressed: file ends after 5 of 100 compressed bytes");
  expectError(
      head + hex("05 00 00"),
      "DATA binary_compressed: file ends before the compressed and uncompressed sizes (8 bytes)");
}

TEST_F(PcdIoTest, HeaderErrors) {
  expectError(
      "VERSION 0.7\nFIELDS x y rgb\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA "
      "ascii\n",
      "line 2: FIELDS has no z: x, y and z are required");
  expectError(kXyzFloat + "WIDTH 3\nHEIGHT 2\nPOINTS 5\nDATA ascii\n",
              "line 7: POINTS 5 disagrees with WIDTH 3 x HEIGHT 2 = 6");
  expectError(
      kXyzFloat + "WIDTH 3\nHEIGHT 2\nPOINTS 6\nDATA binary_lzf\n",
      "line 8: unknown DATA kind \"binary_lzf\" (expected ascii, binary or binary_compressed)");
  expectError("VERSION 0.6\nFIELDS x y z\n",
              "line 1: VERSION 0.6 is not supported (only PCD 0.7, written 0.7 or .7)");
  expectError("VERSION 0.7\nFIELDS x y z\nCOLOR 1\n",
              "line 3: unknown header line \"COLOR\" (PCD v0.7 has VERSION, FIELDS, SIZE, TYPE, "
              "COUNT, WIDTH, "
              "HEIGHT, VIEWPOINT, POINTS, DATA)");
  expectError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nWIDTH 1\nTYPE F F F\n",
              "line 4: expected a TYPE line before WIDTH");
  expectError("VERSION 0.7\nFIELDS x y z\nFIELDS x y z\n",
              "line 3: FIELDS is repeated or out of order (the order is VERSION, FIELDS, SIZE, "
              "TYPE, COUNT, WIDTH, "
              "HEIGHT, VIEWPOINT, POINTS, DATA)");
  expectError("# no version\nFIELDS x y z\n", "line 2: expected a VERSION line before FIELDS");
  expectError(kXyzFloat + "WIDTH 1\nHEIGHT 1\nPOINTS 1\n", "header ends without a DATA line");
  expectError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4\n",
              "line 3: SIZE has 2 values but FIELDS has 3");
  expectError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1\n",
              "line 5: COUNT has 2 values but FIELDS has 3");
  expectError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE U F F\nWIDTH 1\n",
              "field x is TYPE U, SIZE 4, COUNT 1: x, y and z must be float (TYPE F, SIZE 4 or 8, "
              "COUNT 1)");
  expectError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 3\nWIDTH 1\n",
              "field z is TYPE F, SIZE 4, COUNT 3: x, y and z must be float (TYPE F, SIZE 4 or 8, "
              "COUNT 1)");
  expectError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\n",
              "line 4: TYPE \"Q\" of field z is not I, U or F");
  expectError(kXyzFloat + "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 0.5 0 0 0\nPOINTS 1\nDATA ascii\n",
              "line 7: VIEWPOINT quaternion qw qx qy qz has norm 0.5: must be a unit quaternion "
              "(within 1e-3)");
  expectError(kXyzFloat + "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 nan 0 0 0\nPOINTS 1\nDATA ascii\n",
              "line 7: VIEWPOINT quaternion qw qx qy qz is not finite");
  expectError(kXyzFloat + "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 inf 0 1 0 0 0\nPOINTS 1\nDATA ascii\n",
              "line 7: VIEWPOINT translation tx ty tz is not finite");
  expectError(kXyzFloat + "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0\nPOINTS 1\nDATA ascii\n",
              "line 7: VIEWPOINT needs 7 numbers tx ty tz qw qx qy qz");
  expectError(kXyzFloat + "WIDTH -1\n",
              "line 5: WIDTH \"-1\" is not a whole number in [0, 4294967295]");
}

}  // namespace
}  // namespace vantage::io
