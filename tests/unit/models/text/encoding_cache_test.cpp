#include "models/text/encoding_cache.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/corpus.h"
#include "models/text/counts_encoder.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

// Deterministic encoder that counts the texts it encodes: v = {len, first
// byte, salt, ...}.
class FakeEncoder : public Encoder {
 public:
  FakeEncoder(std::string id, std::size_t dim, float salt)
      : id_(std::move(id)), dim_(dim), salt_(salt) {}
  const std::string& id() const override { return id_; }
  std::size_t dim() const override { return dim_; }
  Status Encode(std::string_view text, float* out) const override {
    ++encoded;
    for (std::size_t i = 0; i < dim_; ++i) out[i] = salt_ + static_cast<float>(i);
    out[0] = static_cast<float>(text.size());
    if (dim_ > 1) out[1] = text.empty() ? -1.0f : static_cast<unsigned char>(text[0]);
    return Status::Ok();
  }
  std::vector<float> Direct(std::string_view text) const {
    std::vector<float> v(dim_);
    (void)Encode(text, v.data());
    --encoded;
    return v;
  }
  mutable std::atomic<int> encoded{0};

 private:
  std::string id_;
  std::size_t dim_;
  float salt_;
};

EncodingCache OpenOrDie(const std::string& dir, const Encoder& e) {
  auto r = EncodingCache::Open(dir, e);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  if (!r.ok()) std::abort();
  return std::move(r).value();
}

std::vector<float> Row(const std::vector<float>& m, std::size_t i, std::size_t dim) {
  return {m.begin() + static_cast<std::ptrdiff_t>(i * dim),
          m.begin() + static_cast<std::ptrdiff_t>((i + 1) * dim)};
}

const std::vector<std::string> kTexts = {"alpha", "beta", "alpha", "", "gamma delta"};

TEST(EncodingCacheTest, HitsMissesAndValues) {
  testing::TempDir dir;
  FakeEncoder enc("fake/v1/a", 4, 0.5f);
  auto cache = OpenOrDie(dir.path(), enc);
  EXPECT_THAT(cache.warning(), IsEmpty());
  std::vector<float> out;
  ASSERT_TRUE(cache.EncodeAll(kTexts, &out).ok());
  EXPECT_EQ(cache.misses(), 4u);  // distinct texts
  EXPECT_EQ(cache.hits(), 1u);    // the repeated "alpha"
  EXPECT_EQ(enc.encoded, 4);
  ASSERT_EQ(out.size(), kTexts.size() * 4);
  for (std::size_t i = 0; i < kTexts.size(); ++i)
    EXPECT_EQ(Row(out, i, 4), enc.Direct(kTexts[i])) << i;

  ASSERT_TRUE(cache.EncodeAll(kTexts, &out).ok());
  EXPECT_EQ(cache.hits(), 6u);
  EXPECT_EQ(cache.misses(), 4u);
  EXPECT_EQ(enc.encoded, 4);  // nothing re-encoded
  EXPECT_EQ(cache.size(), 4u);
}

TEST(EncodingCacheTest, ValuesEqualDirectEncodingOfARealEncoder) {
  testing::TempDir dir;
  auto enc = CountsEncoder::Fit({"the cat sat", "the cat ran", "a dog ran"});
  ASSERT_TRUE(enc.ok());
  const std::vector<std::string> texts = {"the cat", "ran ran dog", "", "café the"};
  std::vector<float> out;
  {
    auto cache = OpenOrDie(dir.path(), **enc);
    ASSERT_TRUE(cache.EncodeAll(texts, &out).ok());
  }
  auto cache = OpenOrDie(dir.path(), **enc);  // from disk this time
  std::vector<float> again;
  ASSERT_TRUE(cache.EncodeAll(texts, &again).ok());
  EXPECT_EQ(cache.hits(), texts.size());
  EXPECT_EQ(again, out);
  const std::size_t d = (*enc)->dim();
  for (std::size_t i = 0; i < texts.size(); ++i) {
    std::vector<float> v(d);
    ASSERT_TRUE((*enc)->Encode(texts[i], v.data()).ok());
    EXPECT_EQ(Row(again, i, d), v);
  }
}

TEST(EncodingCacheTest, PersistsAcrossReopen) {
  testing::TempDir dir;
  FakeEncoder enc("fake/v1/a", 3, 0.0f);
  std::vector<float> first;
  {
    auto cache = OpenOrDie(dir.path(), enc);
    ASSERT_TRUE(cache.EncodeAll(kTexts, &first).ok());
    ASSERT_TRUE(cache.Flush().ok());
    EXPECT_TRUE(cache.Flush().ok());  // nothing pending: no-op
  }
  FakeEncoder fresh("fake/v1/a", 3, 0.0f);
  auto cache = OpenOrDie(dir.path(), fresh);
  EXPECT_THAT(cache.warning(), IsEmpty());
  EXPECT_EQ(cache.size(), 4u);
  std::vector<float> second;
  ASSERT_TRUE(cache.EncodeAll(kTexts, &second).ok());
  EXPECT_EQ(fresh.encoded, 0);
  EXPECT_EQ(cache.misses(), 0u);
  EXPECT_EQ(second, first);
}

TEST(EncodingCacheTest, DestructorFlushesPendingVectors) {
  testing::TempDir dir;
  FakeEncoder enc("fake/v1/a", 3, 0.0f);
  std::vector<float> out;
  { ASSERT_TRUE(OpenOrDie(dir.path(), enc).EncodeAll({"x", "y"}, &out).ok()); }
  EXPECT_EQ(OpenOrDie(dir.path(), enc).size(), 2u);
}

TEST(EncodingCacheTest, AnotherEncoderIdNeverReadsTheOthersVectors) {
  testing::TempDir dir;
  FakeEncoder a("fake/v1/a", 3, 100.0f);
  FakeEncoder b("fake/v1/b", 3, 200.0f);
  std::vector<float> out;
  {
    auto ca = OpenOrDie(dir.path(), a);
    ASSERT_TRUE(ca.EncodeAll(kTexts, &out).ok());
  }
  auto cb = OpenOrDie(dir.path(), b);
  EXPECT_NE(cb.path(), OpenOrDie(dir.path(), a).path());
  EXPECT_EQ(cb.size(), 0u);
  ASSERT_TRUE(cb.EncodeAll(kTexts, &out).ok());
  EXPECT_EQ(cb.misses(), 4u);
  for (std::size_t i = 0; i < kTexts.size(); ++i) EXPECT_EQ(Row(out, i, 3), b.Direct(kTexts[i]));
}

TEST(EncodingCacheTest, FileOfAnotherIdUnderThisNameIsRebuilt) {
  // Simulates a file-name collision (or a file copied by hand).
  testing::TempDir dir;
  FakeEncoder a("fake/v1/a", 3, 100.0f);
  FakeEncoder b("fake/v1/b", 3, 200.0f);
  std::string a_path, b_path;
  {
    auto ca = OpenOrDie(dir.path(), a);
    std::vector<float> out;
    ASSERT_TRUE(ca.EncodeAll(kTexts, &out).ok());
    ASSERT_TRUE(ca.Flush().ok());
    a_path = ca.path();
  }
  b_path = dir.path() + "/" + EncodingCache::FileName(b.id());
  fs::copy_file(a_path, b_path);
  auto cb = OpenOrDie(dir.path(), b);
  EXPECT_THAT(cb.warning(), HasSubstr("belongs to encoder \"fake/v1/a\""));
  EXPECT_EQ(cb.size(), 0u);
  std::vector<float> out;
  ASSERT_TRUE(cb.EncodeAll(kTexts, &out).ok());
  for (std::size_t i = 0; i < kTexts.size(); ++i) EXPECT_EQ(Row(out, i, 3), b.Direct(kTexts[i]));
}

TEST(EncodingCacheTest, SameIdOtherDimensionIsRebuilt) {
  testing::TempDir dir;
  FakeEncoder three("fake/v1/a", 3, 0.0f);
  FakeEncoder four("fake/v1/a", 4, 0.0f);  // a buggy encoder that kept its id
  std::vector<float> out;
  { ASSERT_TRUE(OpenOrDie(dir.path(), three).EncodeAll(kTexts, &out).ok()); }
  auto c = OpenOrDie(dir.path(), four);
  EXPECT_THAT(c.warning(), HasSubstr("dimension 3"));
  EXPECT_EQ(c.size(), 0u);
}

class EncodingCacheDamageTest : public ::testing::Test {
 protected:
  // Writes a cache of 4 records for `enc_` and returns its path.
  std::string WriteCache() {
    auto c = OpenOrDie(dir_.path(), enc_);
    std::vector<float> out;
    EXPECT_TRUE(c.EncodeAll({"one", "two", "three", "four"}, &out).ok());
    EXPECT_TRUE(c.Flush().ok());
    return c.path();
  }
  static std::string Bytes(const std::string& path) { return ReadFile(path).value(); }
  static void Put(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  }
  // After a repair: reopens (clean now), checks that `kept` vectors survived
  // and every vector is right (re-encoding what was lost), and that a further
  // reopen sees all of them.
  void ExpectRecovered(std::size_t kept) {
    {
      FakeEncoder fresh("fake/v1/a", 3, 1.0f);
      auto c = OpenOrDie(dir_.path(), fresh);
      EXPECT_THAT(c.warning(), IsEmpty());
      EXPECT_EQ(c.size(), kept);
      std::vector<float> out;
      const std::vector<std::string> texts = {"one", "two", "three", "four"};
      ASSERT_TRUE(c.EncodeAll(texts, &out).ok());
      EXPECT_EQ(c.hits(), kept);
      for (std::size_t i = 0; i < texts.size(); ++i)
        EXPECT_EQ(Row(out, i, 3), enc_.Direct(texts[i])) << i;
    }
    auto c = OpenOrDie(dir_.path(), enc_);
    EXPECT_THAT(c.warning(), IsEmpty());
    EXPECT_EQ(c.size(), 4u);
  }

  static constexpr std::size_t kRecord = 32 + 3 * 4 + 8;
  testing::TempDir dir_;
  FakeEncoder enc_{"fake/v1/a", 3, 1.0f};
};

TEST_F(EncodingCacheDamageTest, FlippedByteInARecordIsDetected) {
  const std::string path = WriteCache();
  std::string b = Bytes(path);
  const std::size_t header = b.size() - 4 * kRecord;
  b[header + kRecord + 40] ^= 0x10;  // a float of the second record
  Put(path, b);
  {
    FakeEncoder probe("fake/v1/a", 3, 1.0f);
    auto c = OpenOrDie(dir_.path(), probe);
    EXPECT_THAT(c.warning(), HasSubstr("checksum"));
    EXPECT_EQ(fs::file_size(path), header + kRecord);  // cut after the good record
  }
  ExpectRecovered(1);
}

TEST_F(EncodingCacheDamageTest, TruncatedLastRecordIsDetected) {
  const std::string path = WriteCache();
  std::string b = Bytes(path);
  Put(path, b.substr(0, b.size() - 5));
  {
    FakeEncoder probe("fake/v1/a", 3, 1.0f);
    auto c = OpenOrDie(dir_.path(), probe);
    EXPECT_THAT(c.warning(), HasSubstr("truncated"));
  }
  ExpectRecovered(3);
}

TEST_F(EncodingCacheDamageTest, DamagedHeaderIsRebuiltEmpty) {
  const std::string path = WriteCache();
  for (std::size_t at : {std::size_t{0}, std::size_t{14}, std::size_t{25}}) {
    std::string b = Bytes(path);
    b[at] ^= 0x01;
    Put(path, b);
    FakeEncoder probe("fake/v1/a", 3, 1.0f);
    auto c = OpenOrDie(dir_.path(), probe);
    EXPECT_THAT(c.warning(), HasSubstr("rebuilt empty")) << at;
    EXPECT_EQ(c.size(), 0u);
    std::vector<float> out;
    ASSERT_TRUE(c.EncodeAll({"one", "two", "three", "four"}, &out).ok());
  }
  ExpectRecovered(4);  // the last iteration's vectors were flushed on close
}

TEST_F(EncodingCacheDamageTest, HeaderOnlyFragmentIsRebuilt) {
  const std::string path = WriteCache();
  Put(path, Bytes(path).substr(0, 10));
  FakeEncoder probe("fake/v1/a", 3, 1.0f);
  auto c = OpenOrDie(dir_.path(), probe);
  EXPECT_THAT(c.warning(), HasSubstr("rebuilt empty"));
  EXPECT_EQ(c.size(), 0u);
}

TEST_F(EncodingCacheDamageTest, FlushAfterFileDeletedRecreatesIt) {
  auto c = OpenOrDie(dir_.path(), enc_);
  fs::remove(c.path());
  std::vector<float> out;
  ASSERT_TRUE(c.EncodeAll({"one"}, &out).ok());
  ASSERT_TRUE(c.Flush().ok());
  auto again = OpenOrDie(dir_.path(), enc_);
  EXPECT_THAT(again.warning(), IsEmpty());
  EXPECT_EQ(again.size(), 1u);
}

TEST_F(EncodingCacheDamageTest, FailedFlushKeepsVectorsPendingAndRetries) {
  // Fault injection: the cache file's path becomes a directory, so open()
  // fails (a permission change would not stop root, who runs CI).
  auto c = OpenOrDie(dir_.path(), enc_);
  std::vector<float> out;
  ASSERT_TRUE(c.EncodeAll({"one", "two"}, &out).ok());
  fs::remove(c.path());
  fs::create_directory(c.path());
  Status s = c.Flush();
  EXPECT_EQ(s.code(), StatusCode::kIOError);
  EXPECT_THAT(s.message(), HasSubstr(c.path()));
  fs::remove(c.path());
  ASSERT_TRUE(c.Flush().ok());  // retried: nothing acknowledged is lost
  auto again = OpenOrDie(dir_.path(), enc_);
  EXPECT_THAT(again.warning(), IsEmpty());
  EXPECT_EQ(again.size(), 2u);
}

TEST(EncodingCacheTest, OpenFailsWhenDirIsAFile) {
  testing::TempDir dir;
  std::ofstream(dir.File("file")) << "x";
  FakeEncoder enc("fake/v1/a", 2, 0.0f);
  auto r = EncodingCache::Open(dir.File("file"), enc);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kIOError);
}

TEST(EncodingCacheTest, ProgressCountsUpToTotal) {
  testing::TempDir dir;
  FakeEncoder enc("fake/v1/a", 2, 0.0f);
  auto cache = OpenOrDie(dir.path(), enc);
  std::vector<std::string> texts;
  texts.reserve(600);
  for (int i = 0; i < 600; ++i) texts.push_back("text " + std::to_string(i % 550));
  std::vector<std::pair<std::size_t, std::size_t>> calls;
  std::vector<float> out;
  ASSERT_TRUE(cache
                  .EncodeAll(texts, &out,
                             [&calls](std::size_t done, std::size_t total) {
                               calls.emplace_back(done, total);
                             })
                  .ok());
  ASSERT_GE(calls.size(), 3u);  // lookups, then chunks of 256 of 550 misses
  for (std::size_t i = 0; i < calls.size(); ++i) {
    EXPECT_EQ(calls[i].second, 600u);
    if (i > 0) {
      EXPECT_GE(calls[i].first, calls[i - 1].first);
    }
  }
  EXPECT_EQ(calls.back().first, 600u);
  EXPECT_EQ(cache.misses(), 550u);
  EXPECT_EQ(cache.hits(), 50u);
}

TEST(EncodingCacheTest, InvalidUtf8NamesTheText) {
  testing::TempDir dir;
  FakeEncoder enc("fake/v1/a", 2, 0.0f);
  auto cache = OpenOrDie(dir.path(), enc);
  std::vector<float> out;
  Status s = cache.EncodeAll({"ok", "fine", "bad \xFF"}, &out);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("text 2"));
  EXPECT_EQ(enc.encoded, 0);
  ASSERT_TRUE(cache.EncodeAll({}, &out).ok());
  EXPECT_TRUE(out.empty());
}

TEST(EncodingCacheTest, FileNameIsSanitisedAndDistinct) {
  const std::string n = EncodingCache::FileName("counts/v1/3f2a0c9d1e7b");
  EXPECT_EQ(n.rfind("counts_v1_3f2a0c9d1e7b-", 0), 0u) << n;
  EXPECT_EQ(n.size(), std::string("counts_v1_3f2a0c9d1e7b-").size() + 16 + 4);
  EXPECT_EQ(n.substr(n.size() - 4), ".bin");
  EXPECT_NE(EncodingCache::FileName("a/b"), EncodingCache::FileName("a_b"));
  EXPECT_LE(EncodingCache::FileName(std::string(500, 'x')).size(), 96u + 1 + 16 + 4);
}

}  // namespace
}  // namespace screener
