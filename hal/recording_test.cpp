// Recording round trip (every record type, bit for bit after the millimetre quantisation), atomic
// writing, and the reader's errors on truncated, corrupt and foreign files.
#include "hal/recording.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "hal/recording_codec.hpp"

namespace testbed::hal {
namespace {

std::string TempPath(const std::string& name) {
  return testing::TempDir() + "/hal_recording_" + std::to_string(getpid()) + "_" + name;
}

RecordingHeader Header() {
  RecordingHeader h;
  h.robot_name = "round-trip robot";
  h.geometry.wheels = {0.035, 0.23, 2578.33};
  h.geometry.camera = {0.1, -0.02, 0.45, 0.01, 0.05, -0.03};
  h.intrinsics = {64, 48, 57.03, 57.03, 31.5, 23.5};
  h.has_ground_truth = true;
  return h;
}

// A frame with the features the codec must survive: zero runs (longer than 64 too), small deltas,
// large jumps, the maximum value, and values that are not whole millimetres (rounded on writing).
DepthFrame Frame(std::int64_t stamp, std::mt19937_64* rng) {
  const CameraIntrinsics k = Header().intrinsics;
  DepthFrame f{stamp, k, std::vector<float>(static_cast<std::size_t>(k.width) * k.height)};
  std::uniform_int_distribution<int> mm(500, 4000), step(-70, 70), coin(0, 9);
  int value = mm(*rng);
  for (std::size_t i = 0; i < f.depth_m.size(); ++i) {
    const int c = coin(*rng);
    if (c == 0) value = mm(*rng);
    value = std::max(1, std::min(65535, value + step(*rng)));
    f.depth_m[i] = c == 1 ? 0.0f : static_cast<float>(value) / 1000.0f + (c == 2 ? 0.0003f : 0.0f);
  }
  for (int u = 0; u < k.width; ++u) f.depth_m[5 * k.width + u] = 0.0f;  // a whole row empty
  f.depth_m[7] = 65.535f;
  f.depth_m[8] = std::numeric_limits<float>::quiet_NaN();  // no measurement
  f.depth_m[9] = -1.0f;                                    // no measurement
  return f;
}

std::vector<Record> WriteSample(const std::string& path, bool finish) {
  std::mt19937_64 rng(5);
  std::string error;
  auto w = RecordingWriter::Create(path, Header(), &error);
  EXPECT_TRUE(w) << error;
  std::vector<Record> written;
  for (int i = 0; i < 5; ++i) {
    const std::int64_t t = 1000000000LL + i * 33333333LL;
    Record enc;
    enc.type = RecordType::kEncoders;
    enc.encoders = {t - 1000, static_cast<std::uint16_t>(65530 + i * 3),
                    static_cast<std::uint16_t>(i)};
    Record gyro;
    gyro.type = RecordType::kGyro;
    gyro.gyro = {t - 500, 0.25 * i, i % 2 == 0, -3.1 + i};
    Record gt;
    gt.type = RecordType::kGroundTruth;
    gt.ground_truth = {t, {1.0 + i, -2.0, 0.5 * i}};
    Record depth;
    depth.type = RecordType::kDepth;
    depth.depth = Frame(t, &rng);
    Record color;
    color.type = RecordType::kColor;
    color.color = {t, 64, 48, std::vector<std::uint8_t>(64 * 48 * 3)};
    for (auto& b : color.color.rgb) b = static_cast<std::uint8_t>(rng());
    EXPECT_TRUE(w->WriteEncoders(enc.encoders));
    EXPECT_TRUE(w->WriteGyro(gyro.gyro));
    EXPECT_TRUE(w->WriteGroundTruth(gt.ground_truth));
    EXPECT_TRUE(w->WriteDepth(depth.depth));
    EXPECT_TRUE(w->WriteColor(color.color));
    for (Record* r : {&enc, &gyro, &gt, &depth, &color}) written.push_back(*r);
  }
  if (finish) {
    EXPECT_TRUE(w->Finish()) << w->error();
  }
  return written;
}

TEST(Recording, RoundTripIsIdenticalRecordForRecord) {
  const std::string path = TempPath("rt.tbrec");
  const std::vector<Record> written = WriteSample(path, true);
  ASSERT_TRUE(IsRecording(path));
  std::string error;
  auto r = RecordingReader::Open(path, &error);
  ASSERT_TRUE(r) << error;
  const RecordingHeader h = r->header(), e = Header();
  EXPECT_EQ(h.robot_name, e.robot_name);
  EXPECT_EQ(h.geometry.wheels.ticks_per_revolution, e.geometry.wheels.ticks_per_revolution);
  EXPECT_EQ(h.geometry.camera.pitch, e.geometry.camera.pitch);
  EXPECT_EQ(h.geometry.camera.yaw, e.geometry.camera.yaw);
  EXPECT_EQ(h.intrinsics.fx, e.intrinsics.fx);
  EXPECT_EQ(h.intrinsics.height, e.intrinsics.height);
  EXPECT_TRUE(h.has_ground_truth);

  std::vector<Record> back;
  Record rec;
  ReadStatus status;
  while ((status = r->Next(&rec)) == ReadStatus::kOk) back.push_back(rec);
  ASSERT_EQ(status, ReadStatus::kEndOfStream) << r->error();
  ASSERT_EQ(back.size(), written.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    const Record &a = written[i], &b = back[i];
    ASSERT_EQ(a.type, b.type) << i;
    switch (a.type) {
      case RecordType::kDepth: {
        EXPECT_EQ(b.stamp_ns, a.depth.stamp_ns);
        EXPECT_EQ(b.depth.intrinsics.width, 64);
        ASSERT_EQ(b.depth.depth_m.size(), a.depth.depth_m.size());
        for (std::size_t j = 0; j < a.depth.depth_m.size(); ++j) {
          // Exactly the millimetre value the camera format holds, as a float.
          const float expected =
              static_cast<float>(DepthToMillimetres(a.depth.depth_m[j])) / 1000.0f;
          ASSERT_EQ(b.depth.depth_m[j], expected) << "pixel " << j << " of record " << i;
        }
        break;
      }
      case RecordType::kColor:
        EXPECT_EQ(b.color.stamp_ns, a.color.stamp_ns);
        EXPECT_EQ(b.color.rgb, a.color.rgb);
        break;
      case RecordType::kEncoders:
        EXPECT_EQ(b.encoders.stamp_ns, a.encoders.stamp_ns);
        EXPECT_EQ(b.encoders.left_ticks, a.encoders.left_ticks);
        EXPECT_EQ(b.encoders.right_ticks, a.encoders.right_ticks);
        break;
      case RecordType::kGyro:
        EXPECT_EQ(b.gyro.stamp_ns, a.gyro.stamp_ns);
        EXPECT_EQ(b.gyro.yaw_rate, a.gyro.yaw_rate);
        EXPECT_EQ(b.gyro.has_angle, a.gyro.has_angle);
        EXPECT_EQ(b.gyro.yaw_angle, a.gyro.yaw_angle);
        break;
      case RecordType::kGroundTruth:
        EXPECT_EQ(b.ground_truth.stamp_ns, a.ground_truth.stamp_ns);
        EXPECT_EQ(b.ground_truth.pose.x, a.ground_truth.pose.x);
        EXPECT_EQ(b.ground_truth.pose.theta, a.ground_truth.pose.theta);
        break;
      default:
        FAIL();
    }
  }
  std::remove(path.c_str());
}

// A smooth image (as rendered or seen: neighbours differ little) is deflated well below its raw
// 3 bytes a pixel, and comes back bit for bit.
TEST(Recording, ColorFramesAreStoredCompressedAndLossless) {
  const std::string path = TempPath("color.tbrec");
  std::string error;
  auto w = RecordingWriter::Create(path, Header(), &error);
  ASSERT_TRUE(w) << error;
  const int n = 20;
  ColorFrame c{1, 64, 48, std::vector<std::uint8_t>(64 * 48 * 3)};
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      std::uint8_t* px = &c.rgb[static_cast<std::size_t>(3 * (v * 64 + u))];
      px[0] = static_cast<std::uint8_t>(2 * u);
      px[1] = static_cast<std::uint8_t>(3 * v);
      px[2] = static_cast<std::uint8_t>(u + v < 40 ? 200 : 30);
    }
  }
  for (int i = 0; i < n; ++i) {
    c.stamp_ns = 1 + i;
    ASSERT_TRUE(w->WriteColor(c)) << w->error();
  }
  ASSERT_TRUE(w->Finish()) << w->error();
  FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  std::fseek(f, 0, SEEK_END);
  const long bytes = std::ftell(f);
  std::fclose(f);
  EXPECT_LT(bytes, n * 64 * 48 * 3 / 4);  // at least 4 times smaller than raw
  auto r = RecordingReader::Open(path, &error);
  ASSERT_TRUE(r) << error;
  Record rec;
  for (int i = 0; i < n; ++i) {
    ASSERT_EQ(r->Next(&rec), ReadStatus::kOk) << r->error();
    ASSERT_EQ(rec.type, RecordType::kColor);
    EXPECT_EQ(rec.color.stamp_ns, 1 + i);
    EXPECT_EQ(rec.color.rgb, c.rgb);
  }
  std::remove(path.c_str());
}

TEST(Recording, MillimetreConversion) {
  EXPECT_EQ(DepthToMillimetres(1.2344f), 1234);
  EXPECT_EQ(DepthToMillimetres(1.2346f), 1235);
  EXPECT_EQ(DepthToMillimetres(0.0f), 0);
  EXPECT_EQ(DepthToMillimetres(-0.5f), 0);
  EXPECT_EQ(DepthToMillimetres(std::numeric_limits<float>::infinity()), 0);
  EXPECT_EQ(DepthToMillimetres(70.0f), 0);
  for (int mm = 1; mm <= 65535; ++mm)
    ASSERT_EQ(DepthToMillimetres(static_cast<float>(mm) / 1000.0f), mm);
}

TEST(Recording, UnfinishedWriterLeavesNoFile) {
  const std::string path = TempPath("unfinished.tbrec");
  WriteSample(path, false);  // destroyed without Finish()
  std::ifstream in(path);
  EXPECT_FALSE(in.good());
  std::string error;
  EXPECT_FALSE(RecordingWriter::Create("/no/such/folder/x.tbrec", Header(), &error));
  EXPECT_NE(error.find("/no/such/folder/x.tbrec"), std::string::npos) << error;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteAll(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

ReadStatus Drain(const std::string& path, std::string* error) {
  auto r = RecordingReader::Open(path, error);
  if (!r) return ReadStatus::kError;
  Record rec;
  ReadStatus s;
  while ((s = r->Next(&rec)) == ReadStatus::kOk) {
  }
  *error = r->error();
  return s;
}

TEST(Recording, TruncatedCorruptAndForeignFilesAreClearErrors) {
  const std::string path = TempPath("good.tbrec"), bad = TempPath("bad.tbrec");
  WriteSample(path, true);
  const std::string bytes = ReadAll(path);
  std::string error;

  WriteAll(bad, bytes.substr(0, bytes.size() - 30));  // cut inside the last records
  EXPECT_EQ(Drain(bad, &error), ReadStatus::kError);
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
  EXPECT_EQ(error.rfind(bad, 0), 0u) << error;

  // The first record starts after the 16 fixed bytes and the header body (its length at byte 12).
  const std::size_t first =
      16 + static_cast<unsigned char>(bytes[12]) + 256 * static_cast<unsigned char>(bytes[13]);
  std::string flipped = bytes;
  flipped[first] = static_cast<char>(0xee);  // record type
  WriteAll(bad, flipped);
  EXPECT_EQ(Drain(bad, &error), ReadStatus::kError);
  EXPECT_NE(error.find("record 0 at byte " + std::to_string(first) + ": unknown record type 238"),
            std::string::npos)
      << error;
  flipped = bytes;
  flipped[first + 4 + 20 + 33 + 40] = 0x7f;  // a length byte of the fourth record (a depth frame)
  WriteAll(bad, flipped);
  EXPECT_EQ(Drain(bad, &error), ReadStatus::kError);
  EXPECT_NE(error.find("record 3"), std::string::npos) << error;

  WriteAll(bad, "FLASER 3 1 2 3 0 0 0 0 0 0 1.0 host 1.0\n");
  EXPECT_FALSE(IsRecording(bad));
  EXPECT_FALSE(RecordingReader::Open(bad, &error));
  EXPECT_NE(error.find("not a testbed recording"), std::string::npos) << error;

  std::string other_version = bytes;
  other_version[8] = 9;
  WriteAll(bad, other_version);
  EXPECT_FALSE(RecordingReader::Open(bad, &error));
  EXPECT_NE(error.find("version 9"), std::string::npos) << error;
  std::remove(path.c_str());
  std::remove(bad.c_str());
}

// Found with the recording fuzz target (fuzz/regressions/recording/, -malloc_limit_mb): a 167-byte
// file whose header says 8192 x 8192 and whose depth record holds nothing but that size made the
// reader allocate the whole 256 MB frame before finding the pixels missing. A corrupt frame is now
// refused before anything is allocated for it, raw or delta coded.
TEST(Recording, ACorruptDepthFrameAllocatesNothing) {
  const std::string path = TempPath("huge.tbrec");
  RecordingHeader h = Header();
  h.intrinsics.width = h.intrinsics.height = 8192;
  std::string error;
  auto w = RecordingWriter::Create(path, h, &error);
  ASSERT_TRUE(w) << error;
  ASSERT_TRUE(w->Finish()) << w->error();
  const std::string bytes = ReadAll(path);
  const std::size_t header_bytes = bytes.size() - 16 - 8;  // all but the end record
  for (const std::uint64_t encoding : {0, 1}) {
    std::string file = bytes.substr(0, header_bytes);
    codec::PutU(&file, static_cast<std::uint8_t>(RecordType::kDepth), 1);
    codec::PutU(&file, encoding, 1);
    codec::PutU(&file, 0, 2);
    codec::PutU(&file, 8, 4);  // payload: width and height only
    codec::PutU(&file, 0, 8);
    codec::PutU(&file, 8192, 4);
    codec::PutU(&file, 8192, 4);
    WriteAll(path, file);
    auto r = RecordingReader::Open(path, &error);
    ASSERT_TRUE(r) << error;
    Record record;
    EXPECT_EQ(r->Next(&record), ReadStatus::kError);
    EXPECT_NE(r->error().find("corrupt depth frame"), std::string::npos) << r->error();
    EXPECT_EQ(record.depth.depth_m.capacity(), 0u) << "encoding " << encoding;
  }
  std::vector<float> depth;
  const std::string two_bytes = "\x80\x80";
  codec::ByteReader reader(two_bytes);
  EXPECT_FALSE(codec::DecodeDepthRows(&reader, 8192, 8192, &depth));
  EXPECT_EQ(depth.capacity(), 0u);
  std::remove(path.c_str());
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)  // GCC
constexpr bool kSanitized = true;
#elif defined(__has_feature)  // clang
constexpr bool kSanitized = __has_feature(address_sanitizer) || __has_feature(thread_sanitizer);
#else
constexpr bool kSanitized = false;
#endif

// In the calling (child) process: limits the address space to 32 MiB more than it is now, then
// reads the two files of the test below. 0 when both are refused as truncated.
int ReadUnderAnAddressLimit(const std::string& header, const std::string& record) {
  long pages = 0;
  std::FILE* statm = std::fopen("/proc/self/statm", "r");
  if (!statm || std::fscanf(statm, "%ld", &pages) != 1) return 3;
  std::fclose(statm);
  const rlim_t limit = static_cast<rlim_t>(pages) * sysconf(_SC_PAGESIZE) + (32u << 20);
  const rlimit address_space = {limit, limit};
  if (setrlimit(RLIMIT_AS, &address_space) != 0) return 4;
  std::string e;
  const bool header_refused =
      !RecordingReader::Open(header, &e) && e.find("truncated") != std::string::npos;
  auto r = RecordingReader::Open(record, &e);
  Record out;
  const bool record_refused = r && r->Next(&out) == ReadStatus::kError &&
                              r->error().find("truncated record") != std::string::npos;
  return header_refused && record_refused ? 0 : 1;
}

// A record (or the header) whose length says 64 MiB in a file that holds a few bytes used to be
// allocated whole before the read found the file short (68 MB for a 159-byte file). The reader now
// reads a MiB at a time: in a child process whose address space may grow by 32 MiB only, both
// files are refused as truncated instead of failing to allocate.
TEST(RecordingDeathTest, ALengthBeyondTheFileCostsOnlyTheBytesThere) {
  if (kSanitized) GTEST_SKIP() << "the sanitizers reserve more address space than the limit allows";
  const std::string good = TempPath("short.tbrec"), header = TempPath("long-header.tbrec"),
                    record = TempPath("long-record.tbrec");
  std::string error;
  auto w = RecordingWriter::Create(good, Header(), &error);
  ASSERT_TRUE(w) << error;
  ASSERT_TRUE(w->Finish()) << w->error();
  const std::string bytes = ReadAll(good);
  std::string file = bytes.substr(0, bytes.size() - 16 - 8);  // all but the end record
  codec::PutU(&file, static_cast<std::uint8_t>(RecordType::kDepth), 1);
  codec::PutU(&file, 0, 3);
  codec::PutU(&file, (64u << 20) - 1, 4);  // a length just under the limit; 16 bytes follow
  codec::PutU(&file, 0, 8);
  codec::PutU(&file, 0, 8);
  codec::PutU(&file, 0, 8);
  WriteAll(record, file);
  std::string fixed = bytes.substr(0, 12);
  codec::PutU(&fixed, (64u << 20) - 1, 4);
  WriteAll(header, fixed);
  EXPECT_EXIT(std::_Exit(ReadUnderAnAddressLimit(header, record)), ::testing::ExitedWithCode(0),
              "");
  std::remove(good.c_str());
  std::remove(header.c_str());
  std::remove(record.c_str());
}

}  // namespace
}  // namespace testbed::hal
