#include "models/text/fasttext_encoder.h"

#include <fasttext/args.h>
#include <fasttext/fasttext.h>
#include <fasttext/vector.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <streambuf>
#include <utility>

#include "common/corpus.h"
#include "common/hash.h"
#include "models/text/word_tokens.h"

namespace screener {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kFasttextIdHexDigits = 12;

// fastText 0.9.x file header (fasttext.cc: FASTTEXT_FILEFORMAT_MAGIC_INT32,
// FASTTEXT_VERSION). Version 11 files have the same layout for unsupervised
// models.
constexpr std::int32_t kFasttextMagic = 793712314;
constexpr std::int32_t kMinVersion = 11;
constexpr std::int32_t kMaxVersion = 12;
// Args::save: 12 x int32 (dim, ws, epoch, minCount, neg, wordNgrams, loss,
// model, bucket, minn, maxn, lrUpdateRate) + double t.
constexpr int kModelCbow = 1, kModelSkipgram = 2, kModelSupervised = 3;
constexpr int kMaxDim = 1 << 16;

static_assert(sizeof(fasttext::real) == sizeof(float), "fastText built with real = float");

// Reads little-endian PODs from a byte buffer, tracking the offset.
class ByteCursor {
 public:
  explicit ByteCursor(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  bool Read(T* v) {
    if (bytes_.size() - pos_ < sizeof(T)) return false;
    std::memcpy(v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  // Reads bytes up to a NUL (consumed, not returned).
  bool ReadCString(std::string_view* s) {
    const std::size_t end = bytes_.find('\0', pos_);
    if (end == std::string_view::npos) return false;
    *s = bytes_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return true;
  }
  bool Skip(std::uint64_t n) {
    if (bytes_.size() - pos_ < n) return false;
    pos_ += static_cast<std::size_t>(n);
    return true;
  }
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  const char* here() const { return bytes_.data() + pos_; }

 private:
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

Status TruncatedModel(const ByteCursor& c, std::size_t total, const char* where) {
  return Status::InvalidArgument(std::string("truncated fastText model (file ends in ") + where +
                                 " at byte " + std::to_string(c.pos()) + " of " +
                                 std::to_string(total) + ")");
}

Status UnusableModel(const std::string& what) {
  return Status::InvalidArgument("not a usable fastText model: " + what);
}

// The fields of Args::save the later sections depend on.
struct FasttextArgsFields {
  std::int32_t dim = 0;
  std::int32_t bucket = 0;
};

// signModel: the magic number and a supported file-format version.
Status CheckFasttextSignature(ByteCursor& c, std::size_t total) {
  std::int32_t magic = 0, version = 0;
  if (!c.Read(&magic) || magic != kFasttextMagic)
    return UnusableModel("bad magic number (not a fastText .bin, or a pre-0.9 model)");
  if (!c.Read(&version)) return TruncatedModel(c, total, "header");
  if (version < kMinVersion || version > kMaxVersion)
    return UnusableModel("unsupported file-format version " + std::to_string(version) +
                         " (supported " + std::to_string(kMinVersion) + ".." +
                         std::to_string(kMaxVersion) + ")");
  return Status::Ok();
}

// Args::save: an unsupervised model with a known loss, a sane dimension and
// consistent character n-gram settings.
Status ReadFasttextArgs(ByteCursor& c, std::size_t total, FasttextArgsFields* out) {
  std::int32_t a[12];
  double t = 0;
  for (auto& v : a)
    if (!c.Read(&v)) return TruncatedModel(c, total, "arguments");
  if (!c.Read(&t)) return TruncatedModel(c, total, "arguments");
  const std::int32_t dim = a[0], loss = a[6], model = a[7], bucket = a[8], minn = a[9],
                     maxn = a[10];
  if (model == kModelSupervised)
    return UnusableModel(
        "a supervised (classification) model; the fasttext encoder needs word vectors "
        "trained with -skipgram or -cbow");
  if (model != kModelCbow && model != kModelSkipgram)
    return UnusableModel("unknown model kind " + std::to_string(model));
  if (loss < 1 || loss > 4) return UnusableModel("unknown loss " + std::to_string(loss));
  if (dim < 1 || dim > kMaxDim)
    return UnusableModel("dimension " + std::to_string(dim) + " out of range");
  if (bucket < 0 || minn < 0 || maxn < 0)
    return UnusableModel("negative bucket/minn/maxn (" + std::to_string(bucket) + "/" +
                         std::to_string(minn) + "/" + std::to_string(maxn) + ")");
  if (maxn > 0 && (bucket == 0 || minn == 0))
    return UnusableModel("character n-grams enabled (maxn > 0) with bucket or minn 0");
  out->dim = dim;
  out->bucket = bucket;
  return Status::Ok();
}

// Counts at or above this break libfasttext's Huffman tree (its sentinel).
constexpr std::int64_t kMaxFasttextCount = 1000000000000000LL;

// Dictionary::save: consistent sizes, not pruned, words then labels, each
// with a count in [1, kMaxFasttextCount) and sorted by count, most frequent
// first (as Dictionary::threshold writes them). The hierarchical softmax
// builds its Huffman tree assuming that order: unsorted counts made
// HierarchicalSoftmaxLoss::buildTree loop on a cycle until memory ran out
// (found by tests/fuzz/fasttext_bin_fuzzer.cpp). Sets `nwords`.
Status ReadFasttextDictionary(ByteCursor& c, std::size_t total, std::int32_t bucket,
                              std::int32_t* nwords) {
  std::int32_t size = 0, nlabels = 0;
  std::int64_t ntokens = 0, pruneidx_size = 0;
  if (!c.Read(&size) || !c.Read(nwords) || !c.Read(&nlabels) || !c.Read(&ntokens) ||
      !c.Read(&pruneidx_size))
    return TruncatedModel(c, total, "dictionary header");
  if (*nwords < 1 || nlabels < 0 || size != static_cast<std::int64_t>(*nwords) + nlabels)
    return UnusableModel("inconsistent dictionary sizes (size " + std::to_string(size) +
                         ", words " + std::to_string(*nwords) + ", labels " +
                         std::to_string(nlabels) + ")");
  if (nlabels > bucket)
    return UnusableModel("more labels than hash buckets (" + std::to_string(nlabels) + " > " +
                         std::to_string(bucket) + ")");
  if (pruneidx_size >= 0) return UnusableModel("a pruned (quantized) dictionary");
  std::int64_t previous = kMaxFasttextCount;
  for (std::int32_t i = 0; i < size; ++i) {
    std::string_view word;
    std::int64_t count = 0;
    std::int8_t type = 0;
    if (!c.ReadCString(&word) || !c.Read(&count) || !c.Read(&type))
      return TruncatedModel(c, total, "dictionary");
    const std::int8_t expected = i < *nwords ? 0 : 1;  // words first, then labels
    if (type != expected)
      return UnusableModel("dictionary entry " + std::to_string(i) + " has bad type");
    if (i == *nwords) previous = kMaxFasttextCount;  // labels are sorted on their own
    if (count < 1 || count >= kMaxFasttextCount)
      return UnusableModel("dictionary entry " + std::to_string(i) + " has count out of range");
    if (count > previous)
      return UnusableModel("dictionary entry " + std::to_string(i) +
                           " is not sorted by count (more frequent than the entry before it)");
    previous = count;
  }
  return Status::Ok();
}

// Input weights beyond this (trained ones are within about 10) could
// overflow fastText's float sums and norms: a model with finite but huge
// weights loaded and then encoded to a non-finite vector (found by
// tests/fuzz/fasttext_bin_fuzzer.cpp).
constexpr float kMaxFasttextWeight = 1e6f;

// Checks that the `floats` weights at `p` (rows of `n`) are finite and
// within kMaxFasttextWeight.
Status CheckFiniteWeights(const char* name, const char* p, std::uint64_t floats, std::int64_t n) {
  for (std::uint64_t k = 0; k < floats; ++k) {
    float f;
    std::memcpy(&f, p + k * sizeof(float), sizeof(float));
    if (!(std::fabs(f) <= kMaxFasttextWeight))  // NaN fails too
      return UnusableModel(std::string(name) + " holds a non-finite or huge (> 1e6) weight (row " +
                           std::to_string(k / static_cast<std::uint64_t>(n)) + ")");
  }
  return Status::Ok();
}

// DenseMatrix::save: a rows x dim matrix, skipped after its checks.
Status SkipFasttextMatrix(ByteCursor& c, std::size_t total, const char* name, std::int64_t rows,
                          std::int32_t dim, bool check_finite) {
  std::int64_t m = 0, n = 0;
  if (!c.Read(&m) || !c.Read(&n)) return TruncatedModel(c, total, name);
  if (m != rows || n != dim)
    return UnusableModel(std::string(name) + " is " + std::to_string(m) + " x " +
                         std::to_string(n) + ", expected " + std::to_string(rows) + " x " +
                         std::to_string(dim));
  const std::uint64_t floats = static_cast<std::uint64_t>(m) * static_cast<std::uint64_t>(n);
  if (floats > c.remaining() / sizeof(float)) return TruncatedModel(c, total, name);
  if (check_finite) SCREENER_RETURN_IF_ERROR(CheckFiniteWeights(name, c.here(), floats, n));
  c.Skip(floats * sizeof(float));
  return Status::Ok();
}

// bool quant, the input matrix, bool qout, the output matrix, then the end.
Status ReadFasttextMatrices(ByteCursor& c, std::size_t total, std::int32_t nwords,
                            const FasttextArgsFields& args) {
  std::uint8_t quant = 0, qout = 0;
  if (!c.Read(&quant)) return TruncatedModel(c, total, "input matrix");
  if (quant != 0) return UnusableModel("a quantized (.ftz) model");
  SCREENER_RETURN_IF_ERROR(SkipFasttextMatrix(
      c, total, "input matrix", static_cast<std::int64_t>(nwords) + args.bucket, args.dim, true));
  if (!c.Read(&qout)) return TruncatedModel(c, total, "output matrix");
  if (qout != 0) return UnusableModel("a quantized output matrix");
  SCREENER_RETURN_IF_ERROR(SkipFasttextMatrix(c, total, "output matrix", nwords, args.dim, false));
  if (c.remaining() != 0)
    return UnusableModel(std::to_string(c.remaining()) + " unexpected bytes after the model");
  return Status::Ok();
}

// Checks that `bytes` is a complete, self-consistent unsupervised fastText
// model that libfasttext can parse without looping, over-allocating or
// indexing out of bounds. The layout follows FastText::saveModel (0.9.x):
// signModel, Args::save, Dictionary::save, bool quant, DenseMatrix::save
// (int64 m, int64 n, m*n floats), bool qout, DenseMatrix::save.
Status ValidateFasttextBin(std::string_view bytes) {
  ByteCursor c(bytes);
  SCREENER_RETURN_IF_ERROR(CheckFasttextSignature(c, bytes.size()));
  FasttextArgsFields args;
  SCREENER_RETURN_IF_ERROR(ReadFasttextArgs(c, bytes.size(), &args));
  std::int32_t nwords = 0;
  SCREENER_RETURN_IF_ERROR(ReadFasttextDictionary(c, bytes.size(), args.bucket, &nwords));
  return ReadFasttextMatrices(c, bytes.size(), nwords, args);
}

// A read-only std::streambuf over memory the caller keeps alive.
class MemoryStreambuf : public std::streambuf {
 public:
  MemoryStreambuf(const char* data, std::size_t size) {
    char* p = const_cast<char*>(data);  // never written through: get area only
    setg(p, p, p + size);
  }
};

// Exposes FastText::checkModel (protected) so a model can be parsed from
// memory exactly as loadModel(filename) would parse the file.
class InMemoryFastText : public fasttext::FastText {
 public:
  void LoadFromStream(std::istream& in) {
    if (!checkModel(in)) throw std::invalid_argument("wrong file format");
    loadModel(in);
  }
};

// 30 bits, so fastText's per-thread and per-block seeds (seed + thread index)
// cannot overflow an int.
int FoldSeed(std::uint64_t seed) { return static_cast<int>((seed ^ (seed >> 32)) & 0x3fffffffULL); }

Status CheckTrainOptions(const FasttextTrainOptions& o) {
  auto range = [](const char* name, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi))
      return Status::InvalidArgument("fasttext: " + std::string(name) + " must be in [" +
                                     std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                                     std::to_string(v));
    return Status::Ok();
  };
  SCREENER_RETURN_IF_ERROR(range("dim", o.dim, 1, kMaxDim));
  SCREENER_RETURN_IF_ERROR(range("epoch", o.epoch, 1, 10000));
  SCREENER_RETURN_IF_ERROR(range("min_count", o.min_count, 1, 1e9));
  SCREENER_RETURN_IF_ERROR(range("minn", o.minn, 0, 100));
  SCREENER_RETURN_IF_ERROR(range("maxn", o.maxn, 0, 100));
  SCREENER_RETURN_IF_ERROR(range("window", o.window, 1, 1000));
  SCREENER_RETURN_IF_ERROR(range("negatives", o.negatives, 1, 1000));
  SCREENER_RETURN_IF_ERROR(range("learning_rate", o.learning_rate, 1e-9, 10));
  SCREENER_RETURN_IF_ERROR(range("bucket", o.bucket, 0, 1e8));
  SCREENER_RETURN_IF_ERROR(range("sampling_threshold", o.sampling_threshold, 0, 1));
  SCREENER_RETURN_IF_ERROR(range("threads", o.threads, 1, 256));
  if (o.maxn > 0 && (o.minn < 1 || o.bucket < 1))
    return Status::InvalidArgument("fasttext: maxn > 0 needs minn >= 1 and bucket >= 1");
  return Status::Ok();
}

// A fresh directory under the system temp dir, removed on destruction.
class ScopedTempDir {
 public:
  static Result<std::unique_ptr<ScopedTempDir>> Create() {
    std::error_code ec;
    const fs::path base = fs::temp_directory_path(ec);
    if (ec) return Status::IOError("fasttext: no temporary directory: " + ec.message());
    std::string tmpl = (base / "screener-fasttext-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr)
      return Status::IOError("fasttext: cannot create a directory in " + base.string() + ": " +
                             std::strerror(errno));
    return std::unique_ptr<ScopedTempDir>(new ScopedTempDir(tmpl));
  }
  ~ScopedTempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  explicit ScopedTempDir(std::string path) : path_(std::move(path)) {}
  std::string path_;
};

// The training texts, normalised, one per line; blank ones left out.
Result<std::string> BuildTrainingCorpus(const std::vector<std::string>& training_texts) {
  std::string corpus;
  for (std::size_t i = 0; i < training_texts.size(); ++i) {
    std::size_t bad = 0;
    if (!IsValidUtf8(training_texts[i], &bad))
      return Status::InvalidArgument("fasttext: training text " + std::to_string(i) +
                                     ": invalid UTF-8 at byte " + std::to_string(bad));
    std::string line = FasttextEncoder::NormalizeText(training_texts[i]);
    if (line.empty()) continue;
    corpus += line;
    corpus += '\n';
  }
  if (corpus.empty())
    return Status::InvalidArgument("fasttext: the " + std::to_string(training_texts.size()) +
                                   " training texts contain no words");
  return corpus;
}

Status WriteCorpusFile(const std::string& path, const std::string& corpus) {
  std::ofstream f(path, std::ios::binary);
  f.write(corpus.data(), static_cast<std::streamsize>(corpus.size()));
  f.close();
  if (!f) return Status::IOError("fasttext: cannot write " + path);
  return Status::Ok();
}

// fastText arguments for skip-gram training on `corpus_path`.
fasttext::Args MakeTrainArgs(const FasttextTrainOptions& options, const std::string& corpus_path,
                             const std::string& model_path) {
  fasttext::Args args;
  args.input = corpus_path;
  args.output = model_path;
  args.model = fasttext::model_name::sg;
  args.loss = options.loss == FasttextLoss::kHierarchicalSoftmax ? fasttext::loss_name::hs
                                                                 : fasttext::loss_name::ns;
  args.dim = options.dim;
  args.epoch = options.epoch;
  args.minCount = options.min_count;
  args.minn = options.minn;
  args.maxn = options.maxn;
  args.ws = options.window;
  args.neg = options.negatives;
  args.lr = options.learning_rate;
  args.bucket = options.maxn > 0 ? options.bucket : 0;
  args.t = options.sampling_threshold;
  args.wordNgrams = 1;
  args.thread = options.threads;
  args.seed = FoldSeed(options.seed);
  args.verbose = 0;
  return args;
}

// Trains with `args` and saves the model to args.output, reporting progress.
Status RunFasttextTraining(const fasttext::Args& args, const FasttextTrainOptions& options) {
  fasttext::FastText::TrainCallback callback;
  if (options.progress)
    callback = [&options](float progress, float, double, double, int64_t) {
      options.progress(std::min(1.0, std::max(0.0, static_cast<double>(progress))));
    };
  try {
    fasttext::FastText ft;
    ft.train(args, callback);
    ft.saveModel(args.output);
  } catch (const fasttext::DenseMatrix::EncounteredNaNError&) {
    return Status::Internal("fasttext: training diverged (NaN); lower learning_rate");
  } catch (const std::invalid_argument& e) {
    return Status::InvalidArgument(std::string("fasttext: training failed: ") + e.what());
  } catch (const std::exception& e) {
    return Status::Internal(std::string("fasttext: training failed: ") + e.what());
  }
  if (options.progress) options.progress(1.0);
  return Status::Ok();
}

// Writes the model bytes to `out_bin`, creating its directory.
Status WriteModelFile(const std::string& out_bin, const std::string& bytes) {
  std::error_code ec;
  const fs::path parent = fs::path(out_bin).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) return Status::IOError(parent.string() + ": cannot create directory: " + ec.message());
  return WriteFileAtomically(out_bin, bytes);
}

}  // namespace

struct FasttextEncoder::Impl {
  InMemoryFastText model;
  mutable std::mutex mu;  // guards calls into `model` (see header)
  std::string id;
  std::string sha256;
  std::size_t dim = 0;
  std::size_t vocabulary_size = 0;
};

FasttextEncoder::FasttextEncoder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FasttextEncoder::~FasttextEncoder() = default;

const std::string& FasttextEncoder::id() const { return impl_->id; }
std::size_t FasttextEncoder::dim() const { return impl_->dim; }
const std::string& FasttextEncoder::bin_sha256() const { return impl_->sha256; }
std::size_t FasttextEncoder::vocabulary_size() const { return impl_->vocabulary_size; }

std::vector<std::string> FasttextEncoder::dimension_names() const {
  std::vector<std::string> names;
  names.reserve(impl_->dim);
  for (std::size_t i = 0; i < impl_->dim; ++i) names.push_back("ft:" + std::to_string(i));
  return names;
}

std::string FasttextEncoder::NormalizeText(std::string_view text) {
  thread_local std::vector<std::string> tokens;
  TokenizeWords(text, &tokens);
  std::string out;
  for (const auto& t : tokens) {
    if (!out.empty()) out += ' ';
    out += t;
  }
  return out;
}

Result<std::unique_ptr<FasttextEncoder>> FasttextEncoder::FromBytes(std::string bytes,
                                                                    const std::string& origin) {
  Status valid = ValidateFasttextBin(bytes);
  if (!valid.ok()) return valid.WithContext(origin);
  auto impl = std::make_unique<Impl>();
  try {
    MemoryStreambuf buf(bytes.data(), bytes.size());
    std::istream in(&buf);
    impl->model.LoadFromStream(in);
  } catch (const std::exception& e) {
    return Status::InvalidArgument(origin + ": fastText could not load the model: " + e.what());
  }
  impl->dim = static_cast<std::size_t>(impl->model.getDimension());
  impl->vocabulary_size = static_cast<std::size_t>(impl->model.getDictionary()->nwords());
  impl->sha256 = Sha256Hex(bytes);
  impl->id = "fasttext/v1/" + impl->sha256.substr(0, kFasttextIdHexDigits);
  return std::unique_ptr<FasttextEncoder>(new FasttextEncoder(std::move(impl)));
}

Result<std::unique_ptr<FasttextEncoder>> FasttextEncoder::Load(const std::string& bin_path) {
  auto bytes = ReadFile(bin_path);
  if (!bytes.ok()) return bytes.status();
  return FromBytes(std::move(bytes).value(), bin_path);
}

Result<std::unique_ptr<FasttextEncoder>> FasttextEncoder::Train(
    const std::vector<std::string>& training_texts, const FasttextTrainOptions& options,
    const std::string& out_bin) {
  SCREENER_RETURN_IF_ERROR(CheckTrainOptions(options));
  SCREENER_ASSIGN_OR_RETURN(std::string corpus, BuildTrainingCorpus(training_texts));
  SCREENER_ASSIGN_OR_RETURN(auto tmp, ScopedTempDir::Create());
  const std::string corpus_path = tmp->File("corpus.txt");
  const std::string model_path = tmp->File("model.bin");
  SCREENER_RETURN_IF_ERROR(WriteCorpusFile(corpus_path, corpus));
  SCREENER_RETURN_IF_ERROR(
      RunFasttextTraining(MakeTrainArgs(options, corpus_path, model_path), options));
  SCREENER_ASSIGN_OR_RETURN(std::string bytes, ReadFile(model_path));
  SCREENER_RETURN_IF_ERROR(WriteModelFile(out_bin, bytes));
  return FromBytes(std::move(bytes), out_bin);
}

Status FasttextEncoder::Encode(std::string_view text, float* out) const {
  std::size_t bad = 0;
  if (!IsValidUtf8(text, &bad))
    return Status::InvalidArgument("fasttext: text: invalid UTF-8 at byte " + std::to_string(bad));
  const std::string line = NormalizeText(text);
  const std::size_t d = impl_->dim;
  // Empty `line` included: getSentenceVector then returns zeros (no words).
  try {
    fasttext::Vector vec(static_cast<std::int64_t>(d));
    std::istringstream in(line);
    {
      std::lock_guard<std::mutex> lock(impl_->mu);
      impl_->model.getSentenceVector(in, vec);
    }
    for (std::size_t i = 0; i < d; ++i) {
      if (!std::isfinite(vec[static_cast<std::int64_t>(i)]))
        return Status::Internal("fasttext: non-finite sentence vector (model " + impl_->id + ")");
      out[i] = vec[static_cast<std::int64_t>(i)];
    }
  } catch (const std::exception& e) {
    return Status::Internal(std::string("fasttext: getSentenceVector failed: ") + e.what());
  }
  return Status::Ok();
}

}  // namespace screener
