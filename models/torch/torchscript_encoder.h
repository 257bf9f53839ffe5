// TorchscriptEncoder: any sentence encoder exported to TorchScript
// (skip-thought, SBERT, ...), run with libtorch on CPU, fed by the C++
// WordPiece tokenizer (wordpiece.h). docs/torchscript-encoder.md shows how
// to export a model and its vocab.txt.
//
// Module contract:
//   forward(input_ids: Tensor[int64, B x L], attention_mask: Tensor[int64, B x L])
//       -> Tensor[float, B x dim]
// Rows are [CLS] pieces... [SEP] followed by [PAD] ids with attention_mask 0
// (the layout of Hugging Face tokenizers with padding=True). Any floating
// output dtype is accepted and converted to float32.
//
// Load() validates the module before it is used: it runs forward on a 1-row
// probe batch (the empty text, "[CLS] [SEP]") to learn dim, then on a batch
// of the empty text and a row of max_len ids made of the highest vocab id
// (only that row when batch_size is 1). So a module that ignores the batch
// dimension, a vocab larger than the model's embedding table, or a max_len
// beyond the model's position limit fails at load, not mid-run.
//
// Empty text (or text with no tokens, e.g. only control characters) encodes
// to the module's output for "[CLS] [SEP]".
//
// id(): "torchscript/v1/<sha256(module file)[:12]>/<sha256(vocab file)[:12]>/len=<max_len>",
// with "/cased" appended when do_lower_case is false (the tokenisation, and
// so the vectors, differ).
//
// Thread-safety: Encode()/EncodeBatch() are const and safe to call
// concurrently. With serialize_forward (the default) calls into the module are
// serialised by a mutex: libtorch's interpreter is safe for concurrent
// forward() only when the module does not mutate its own attributes during
// forward, which cannot be checked for an arbitrary exported module
// (pytorch/pytorch#51452). Each forward call still uses libtorch's intra-op
// thread pool. Tokenisation runs outside the lock.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "models/text/encoder.h"
#include "models/text/wordpiece.h"

namespace screener {

struct TorchscriptOptions {
  // Ids per text including [CLS] and [SEP] (default 128); longer texts keep
  // their first max_len - 2 pieces. Must be >= 2. Larger costs time in
  // attention models; most spoken responses fit in 128.
  std::size_t max_len = 128;
  // Texts per forward call in EncodeBatch (default 32). Larger batches run
  // faster per text but hold more activations in memory. Must be >= 1; 1
  // also keeps the load probes to one row (for modules traced at batch size 1).
  std::size_t batch_size = 32;
  // WordPiece lower-casing and accent stripping (default true). Must match
  // the model's tokenizer: true for "uncased" models.
  bool do_lower_case = true;
  // Pad every batch to max_len instead of to its longest row (default
  // false). Needed only for modules traced with a fixed sequence length.
  bool pad_to_max_len = false;
  // > 0: call torch::set_num_threads(num_threads) at Load. This is
  // process-wide (affects every libtorch user in the process). 0 (default)
  // leaves libtorch's default (torch::get_num_threads(); OMP_NUM_THREADS
  // applies).
  int num_threads = 0;
  // Serialise forward() calls with a mutex (default true; see the class
  // comment). Set false only for a module known not to mutate its state in
  // forward, to let concurrent Encode() calls run the model in parallel.
  bool serialize_forward = true;
};

class TorchscriptEncoder : public Encoder {
 public:
  // Loads the TorchScript module at `module_path` (CPU, eval mode) and the
  // WordPiece vocab at `vocab_path`, and probes the module (see above).
  // Errors, each naming the file:
  //   kNotFound        either file does not exist;
  //   kIOError         a file cannot be read;
  //   kInvalidArgument bad options; a bad vocab (wordpiece.h); a file that is
  //                    not a TorchScript module; a module without forward, or
  //                    whose forward does not take exactly (input_ids,
  //                    attention_mask) tensors; a probe that throws, returns a
  //                    non-tensor (e.g. a tuple), a tensor that is not 2-D, not
  //                    floating point, has the wrong number of rows, zero
  //                    columns, or non-finite values.
  static Result<std::unique_ptr<TorchscriptEncoder>> Load(const std::string& module_path,
                                                          const std::string& vocab_path,
                                                          TorchscriptOptions options = {});

  ~TorchscriptEncoder() override;
  TorchscriptEncoder(const TorchscriptEncoder&) = delete;
  TorchscriptEncoder& operator=(const TorchscriptEncoder&) = delete;

  const std::string& id() const override { return id_; }
  std::size_t dim() const override { return dim_; }

  // Errors: kInvalidArgument for invalid UTF-8; kInternal when forward throws
  // or returns a batch of the wrong shape or with non-finite values (the
  // message names the module file).
  Status Encode(std::string_view text, float* out) const override;

  // Tokenises all texts, sorts them by length (less padding) and runs
  // batches of options.batch_size; rows of *out follow `texts`. Errors as
  // Encode(); on error *out is unspecified.
  Status EncodeBatch(const std::vector<std::string_view>& texts,
                     std::vector<float>* out) const override;

  const WordpieceTokenizer& tokenizer() const { return tokenizer_; }
  const TorchscriptOptions& options() const { return options_; }
  const std::string& module_path() const { return module_path_; }

 private:
  struct Model;  // libtorch state, defined in the .cpp.

  TorchscriptEncoder(std::unique_ptr<Model> model, WordpieceTokenizer tokenizer,
                     TorchscriptOptions options, std::string module_path);
  // Runs forward on one padded batch; writes batch.rows x dim_ floats.
  Status RunBatch(const WordpieceBatch& batch, float* out) const;
  // Load probe 1: the empty text (encoded into *empty), one row; sets dim_.
  Status ProbeEmptyText(WordpieceEncoding* empty);
  // Load probe 2: max_len ids of the highest vocab id, after `empty` as a
  // second, shorter row (alone when batch_size is 1).
  Status ProbeLongestText(const WordpieceEncoding& empty) const;

  std::unique_ptr<Model> model_;
  WordpieceTokenizer tokenizer_;
  TorchscriptOptions options_;
  std::string module_path_;
  std::string id_;
  std::size_t dim_ = 0;
};

}  // namespace screener
