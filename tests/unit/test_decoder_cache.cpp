// The decoder cache (`--decoder-cache DIR`, frontend/src/decoder_store.hpp) through the
// builder: a good entry is reused with the very decoders a solve gives, and an entry that does
// not check out (truncated, altered, of another shape or version or build, with a huge header)
// is never used: it is reported in one line naming the file and why, solved again and
// replaced, so that the next build hits.

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "decoder_store.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/run/load.hpp"
#include "test_files.hpp"

namespace nefsim::frontend {
namespace {

namespace fs = std::filesystem;

// Byte offsets of the header's fields (the layout in decoder_store.hpp).
constexpr std::size_t kFormatAt = 8, kIdentityAt = 16, kRowsAt = 32, kColsAt = 40, kPayloadAt = 56;

// One decoded connection (decoders 1 x n), so the cache holds one entry.
std::string model(int n_neurons) {
  return "seed: 5\n"
         "nodes:\n"
         "  - {name: stim, output: 0.5}\n"
         "  - {name: sink, size_in: 1}\n"
         "ensembles:\n"
         "  - {name: a, n_neurons: " +
         std::to_string(n_neurons) +
         ", dimensions: 1}\n"
         "connections:\n"
         "  - {pre: stim, post: a}\n"
         "  - {pre: a, post: sink}\n";
}

const BuiltConnection& decoded_connection(const BuiltModel& m) {
  for (const BuiltConnection& c : m.connections)
    if (c.decoded()) return c;
  throw std::logic_error("the model has no decoded connection");
}

const DecodedConnection& decoded(const BuiltModel& m) { return *decoded_connection(m).decoded(); }

bool from_cache(const BuiltModel& m) {
  return decoded(m).solve.method.ends_with("(from the decoder cache)");
}

class DecoderCacheTest : public ::testing::Test {
 protected:
  const fs::path dir =
      fs::temp_directory_path() / ("nefsim_decoder_cache_" + std::to_string(::getpid()) + "_" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());

  void SetUp() override { fs::remove_all(dir); }
  void TearDown() override { fs::remove_all(dir); }

  BuiltModel build_with(const std::string& cache, int n_neurons = 30) const {
    const ModelFile f = nefsim::parse_model_text(model(n_neurons), "m.yaml");
    return build(f.network, BuildOptions{f.run.dt, cache});
  }
  BuiltModel build_cached(int n_neurons = 30) const { return build_with(dir.string(), n_neurons); }

  // The cache's one entry.
  fs::path entry() const {
    fs::path found;
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir)) found = e.path(), ++n;
    EXPECT_EQ(n, 1) << "the cache should hold exactly one file (no temporary files left)";
    return found;
  }

  static std::string bytes_of(const fs::path& p) { return nefsim::test::read_file(p); }
  static void write(const fs::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
  }

  // Damages the entry a first build wrote, then checks that the next build ignores it with a
  // warning naming the file and `reason`, solves the same decoders a cacheless build does, and
  // leaves a good entry that a third build reuses.
  void expect_ignored(const std::function<void(std::string&)>& damage, const std::string& reason) {
    const BuiltModel fresh = build_with("");
    build_cached();
    const fs::path file = entry();
    std::string bytes = bytes_of(file);
    damage(bytes);
    write(file, bytes);

    ::testing::internal::CaptureStderr();
    const BuiltModel again = build_cached();
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("warning: decoder cache entry '" + file.string() + "': "), std::string::npos)
        << err;
    EXPECT_NE(err.find(reason), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(from_cache(again));
    EXPECT_EQ(decoded(again).decoders, decoded(fresh).decoders);
    EXPECT_EQ(decoded(again).solve.rmses, decoded(fresh).solve.rmses);

    ::testing::internal::CaptureStderr();
    const BuiltModel third = build_cached();
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
    EXPECT_TRUE(from_cache(third));
    EXPECT_EQ(decoded(third).decoders, decoded(fresh).decoders);
  }
};

template <class T>
void put(std::string& bytes, std::size_t at, T value) {
  std::memcpy(bytes.data() + at, &value, sizeof value);
}

TEST_F(DecoderCacheTest, GoodEntryIsReusedWithIdenticalDecoders) {
  const BuiltModel fresh = build_with("");
  ::testing::internal::CaptureStderr();
  const BuiltModel first = build_cached();
  const BuiltModel second = build_cached();
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_FALSE(from_cache(first));
  EXPECT_TRUE(from_cache(second));
  EXPECT_EQ(decoded(second).decoders, decoded(fresh).decoders);
  EXPECT_EQ(decoded(second).solve.rmses, decoded(fresh).solve.rmses);
  EXPECT_EQ(decoded_connection(second).weights.toDense(),
            decoded_connection(fresh).weights.toDense());
  EXPECT_EQ(entry().extension(), ".decoders");
}

TEST_F(DecoderCacheTest, TruncatedEntryIsSolvedAgain) {
  expect_ignored([](std::string& b) { b.resize(b.size() / 2); }, "its header describes");
  fs::remove_all(dir);
  expect_ignored([](std::string& b) { b.resize(20); }, "too short for an entry's header");
}

TEST_F(DecoderCacheTest, FlippedPayloadByteIsSolvedAgain) {
  expect_ignored([](std::string& b) { b[kPayloadAt + 3] ^= 0x10; }, "checksum does not match");
}

TEST_F(DecoderCacheTest, EntryOfAnotherShapeIsSolvedAgain) {
  // A good entry of a 31-neuron problem in the 30-neuron problem's place.
  build_cached(31);
  const std::string other = bytes_of(entry());
  fs::remove_all(dir);
  expect_ignored([&](std::string& b) { b = other; },
                 "holds 1 x 31 decoders and 1 RMSEs; the problem needs 1 x 30");
}

TEST_F(DecoderCacheTest, HugeHeaderSizesAreRefusedBeforeAnyAllocation) {
  const std::int64_t huge = std::int64_t{1} << 40;
  expect_ignored(
      [&](std::string& b) {
        put(b, kRowsAt, huge);
        put(b, kColsAt, huge);
      },
      "holds 1099511627776 x 1099511627776 decoders");
  fs::remove_all(dir);
  // A file far larger than any entry for the problem is not even read.
  expect_ignored([](std::string& b) { b.append(1 << 20, 'x'); },
                 "an entry for this problem has at most");
}

TEST_F(DecoderCacheTest, WrongVersionOrBuildOrMagicIsSolvedAgain) {
  expect_ignored([](std::string& b) { put(b, kFormatAt, std::uint32_t{1}); },
                 "has format version 1; this nefsim reads version 2");
  fs::remove_all(dir);
  expect_ignored([](std::string& b) { b[kIdentityAt] ^= 1; }, "written by another build of nefsim");
  fs::remove_all(dir);
  expect_ignored([](std::string& b) { b[0] = 'N'; }, "is not a decoder cache entry");
}

TEST_F(DecoderCacheTest, NonFiniteValuesAreSolvedAgainEvenWithAGoodChecksum) {
  expect_ignored(
      [](std::string& b) {
        decoder_entry::Entry e =
            decoder_entry::decode(b, "entry", 1, 30, decoder_entry::build_identity());
        e.decoders(0, 7) = std::numeric_limits<double>::quiet_NaN();
        e.info.method = "cholesky";
        b = decoder_entry::encode(e.decoders, e.info, decoder_entry::build_identity());
      },
      "holds a non-finite decoder");
}

}  // namespace
}  // namespace nefsim::frontend
