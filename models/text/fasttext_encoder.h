// The `fasttext` encoder: averaged word vectors (the method's "w2v" row of
// Table 1), from a fastText skipgram/cbow model with character n-grams
// (libfasttext, Bojanowski et al. 2017).
//
// Two ways to get one: Train() on the training texts of a split (skipgram,
// subwords 3..6, writes the .bin), or Load() a user-supplied .bin.
//
// Text normalisation: a response is tokenised with TokenizeWords()
// (screener/models/word_tokens.h: ASCII lower-cased, punctuation dropped,
// UTF-8 words kept whole) and the tokens are joined with single spaces before
// fastText sees them; Train() writes its training file the same way, so
// training and encoding see identical words. A user-supplied model should be
// trained on similarly normalised text (e.g. by `screener-lab embed train`).
//
// Response vector = fastText's FastText::getSentenceVector() for
// unsupervised models: for each whitespace-separated word, its word vector
// (the mean of the input rows of the word itself, when in the vocabulary, and
// of its hashed character n-grams "<wo", "wor", ...; an out-of-vocabulary
// word gets the mean of its n-grams only) is divided by its L2 norm; the
// response vector is the mean of these unit vectors over the words whose
// vector is non-zero. Words with a zero vector (no n-grams, e.g. an OOV word
// shorter than minn-2 characters when maxn = 0) are skipped; empty text, or
// text without such words, encodes to all zeros.
//
// id() = "fasttext/v1/" + the first 12 hex digits of SHA-256 of the .bin
// bytes (the normalisation above is part of "v1").
//
// Accepted files: fastText binary models (magic 793712314, file-format
// version 11 or 12, as written by fastText 0.9.x) trained with -skipgram or
// -cbow. The whole file is validated structurally (header, arguments,
// dictionary, matrix shapes, exact length, finite input weights) before
// libfasttext parses it, because libfasttext does not check its input: a
// truncated file makes it read until memory runs out, and out-of-range rows
// trip asserts that abort. Supervised (classification) and quantized (.ftz)
// models are rejected.
//
// Memory: Load() reads the whole file and then parses it, so the peak is about
// twice the file size (a trained default model is ~40 MB; see
// FasttextTrainOptions::bucket), plus 40 MB for a negative-sampling model's
// sampling table (FasttextLoss).
//
// Thread-safety: Encode() is safe to call concurrently. Calls into the model
// are serialised by an internal mutex because FastText::getSentenceVector()
// is non-const and libfasttext documents no thread-safety (in 0.9.2 it only
// reads shared state, but that is not a contract).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "models/text/encoder.h"

namespace screener {

// Output loss of the skipgram model.
enum class FasttextLoss {
  // Negative sampling (fastText's and word2vec's skipgram default). libfasttext
  // builds a 10M-entry (40 MB) sampling table whenever such a model is trained
  // or loaded (~0.2 s).
  kNegativeSampling,
  // Hierarchical softmax: cheaper to train and loads in milliseconds; word2vec
  // reports it better for infrequent words, negative sampling for frequent
  // ones. Sentence vectors use only the input matrix, so either works here.
  kHierarchicalSoftmax,
};

// Training hyper-parameters. Defaults suit small corpora (a few hundred to a
// few hundred thousand responses); fastText's own defaults are for
// billion-word corpora.
struct FasttextTrainOptions {
  // Vector length (default 100; fastText's default, the paper used 300-d
  // Word2Vec, which a corpus of interviews is too small to fill).
  int dim = 100;
  // Passes over the training texts (default 10; fastText uses 5 on large
  // corpora; small corpora need more passes).
  int epoch = 10;
  // Words seen fewer times get no word row of their own (their n-grams still
  // train through other words and give them vectors). Default 2 (fastText: 5).
  int min_count = 2;
  // Character n-gram lengths (fastText's skipgram defaults, 3..6). maxn 0
  // disables subwords.
  int minn = 3;
  int maxn = 6;
  // Context window (default 5) and negative samples per positive (default 5).
  int window = 5;
  int negatives = 5;
  // Initial learning rate, decayed linearly to 0 (default 0.05).
  double learning_rate = 0.05;
  // Hash buckets for character n-grams (default 100,000; fastText: 2,000,000).
  // The .bin holds (vocabulary + bucket) x dim floats, about 40 MB at the
  // defaults; fewer buckets mean smaller files and more n-gram collisions.
  int bucket = 100000;
  // Output loss (default negative sampling, as fastText).
  FasttextLoss loss = FasttextLoss::kNegativeSampling;
  // Sub-sampling threshold for frequent words (default 1e-4, as fastText).
  double sampling_threshold = 1e-4;
  // Seeds fastText's initialisation and sampling (folded to a non-negative
  // 30-bit int: (seed ^ seed >> 32) & 0x3fffffff, so fastText's seed +
  // thread index cannot overflow).
  std::uint64_t seed = 1;
  // Training threads. With 1 (the default) training is deterministic: the
  // same texts, options and seed give a byte-identical .bin (fastText then
  // reads the file in one pass in order with one seeded generator). With more
  // threads fastText's lock-free (Hogwild) updates make the result vary.
  int threads = 1;
  // Called from the training thread with the fraction done in [0, 1], about
  // every 64 lines and once with 1.0 at the end (null: no calls).
  std::function<void(double)> progress;
};

class FasttextEncoder final : public Encoder {
 public:
  // Trains a skipgram model on `training_texts` (never pass test texts) and
  // writes it to `out_bin` atomically (parent directories are created).
  // The training file is written to a fresh temporary directory, one
  // normalised text per line (texts without tokens are left out), and
  // removed afterwards. The returned encoder is loaded from the written
  // bytes, so it equals Load(out_bin).
  // Errors: kInvalidArgument for options out of range, a text that is not
  // valid UTF-8 (message names its index), texts without any word, or texts
  // fastText refuses (e.g. "Empty vocabulary": no word reaches min_count);
  // kIOError when the temporary files or `out_bin` cannot be written;
  // kInternal when fastText fails (e.g. training diverged to NaN).
  static Result<std::unique_ptr<FasttextEncoder>> Train(
      const std::vector<std::string>& training_texts, const FasttextTrainOptions& options,
      const std::string& out_bin);

  // Loads a fastText .bin. Errors: kNotFound for a missing file, kIOError
  // when it cannot be read, kInvalidArgument when it is not an accepted
  // fastText model (the message names the file and what is wrong: bad magic,
  // unsupported version, supervised or quantized model, truncated, trailing
  // bytes, inconsistent shapes, non-finite weights).
  static Result<std::unique_ptr<FasttextEncoder>> Load(const std::string& bin_path);

  ~FasttextEncoder() override;
  FasttextEncoder(const FasttextEncoder&) = delete;
  FasttextEncoder& operator=(const FasttextEncoder&) = delete;

  const std::string& id() const override;
  std::size_t dim() const override;
  // "ft:0" ... "ft:<dim-1>".
  std::vector<std::string> dimension_names() const override;
  // Writes the sentence vector (see above). Errors: kInvalidArgument for text
  // that is not valid UTF-8; kInternal if fastText throws or yields a
  // non-finite value (never expected after validation).
  Status Encode(std::string_view text, float* out) const override;

  // Lower-case hex SHA-256 of the .bin bytes.
  const std::string& bin_sha256() const;
  // Words in the model's vocabulary (fastText counts its end-of-line token
  // "</s>" as one).
  std::size_t vocabulary_size() const;

  // The text fastText sees for `text`: TokenizeWords() tokens joined by ' '.
  static std::string NormalizeText(std::string_view text);

 private:
  struct Impl;
  explicit FasttextEncoder(std::unique_ptr<Impl> impl);
  // Validates `bytes` and loads the model; `origin` names it in errors.
  static Result<std::unique_ptr<FasttextEncoder>> FromBytes(std::string bytes,
                                                            const std::string& origin);

  std::unique_ptr<Impl> impl_;
};

}  // namespace screener
