#include "models/torch/torchscript_encoder.h"

#include <ATen/Parallel.h>
#include <caffe2/serialize/read_adapter_interface.h>
#include <torch/script.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <numeric>
#include <sstream>
#include <string_view>
#include <utility>

#include "common/corpus.h"
#include "common/hash.h"

namespace screener {
namespace {

constexpr std::size_t kIdHashChars = 12;
constexpr std::size_t kMaxErrorChars = 400;

// One line of a libtorch exception for a Status: no C++ backtrace; for
// TorchScript interpreter errors (which start with a TorchScript traceback),
// the last line, which holds the Python-level error ("RuntimeError: ...").
std::string TorchErrorSummary(const std::exception& e) {
  const auto* c10_error = dynamic_cast<const c10::Error*>(&e);
  const std::string text = c10_error ? c10_error->what_without_backtrace() : e.what();
  std::vector<std::string_view> lines;
  std::string_view rest = text;
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    std::string_view line = rest.substr(0, nl);
    rest.remove_prefix(nl == std::string_view::npos ? rest.size() : nl + 1);
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.remove_suffix(1);
    if (!line.empty()) lines.push_back(line);
  }
  if (lines.empty()) return "unknown libtorch error";
  const bool interpreter = text.find("Traceback of TorchScript") != std::string::npos;
  std::string summary(interpreter ? lines.back() : lines.front());
  if (summary.size() > kMaxErrorChars) summary = summary.substr(0, kMaxErrorChars) + "...";
  return summary;
}

// Lets torch::jit::load read the bytes already in memory (no second copy, and
// exactly the bytes that were hashed).
class BytesReadAdapter : public caffe2::serialize::ReadAdapterInterface {
 public:
  explicit BytesReadAdapter(std::string_view bytes) : bytes_(bytes) {}
  size_t size() const override { return bytes_.size(); }
  size_t read(uint64_t pos, void* buf, size_t n, const char* /*what*/) const override {
    if (pos >= bytes_.size()) return 0;
    const size_t count = std::min<size_t>(n, bytes_.size() - pos);
    std::copy_n(bytes_.data() + pos, count, static_cast<char*>(buf));
    return count;
  }

 private:
  std::string_view bytes_;
};

std::string ShapeString(const torch::Tensor& t) {
  std::string s = "[";
  for (std::int64_t d = 0; d < t.dim(); ++d) {
    if (d > 0) s += ", ";
    s += std::to_string(t.size(d));
  }
  return s + "]";
}

// Builds an int64 rows x cols tensor owning a copy of `values`.
torch::Tensor ToTensor(const std::vector<std::int64_t>& values, std::size_t rows,
                       std::size_t cols) {
  return torch::from_blob(const_cast<std::int64_t*>(values.data()),
                          {static_cast<std::int64_t>(rows), static_cast<std::int64_t>(cols)},
                          torch::kLong)
      .clone();
}

// Checks forward's schema: (self, input_ids: Tensor, attention_mask: Tensor),
// further parameters allowed only with defaults. Returns the problem, or "".
std::string CheckForwardSchema(const torch::jit::Method& forward) {
  const c10::FunctionSchema& schema = forward.function().getSchema();
  const std::vector<c10::Argument>& args = schema.arguments();
  std::ostringstream signature;
  signature << schema;
  const std::string expected =
      "; expected forward(self, input_ids: Tensor, attention_mask: Tensor)";
  // args[0] is self.
  const std::size_t inputs = args.empty() ? 0 : args.size() - 1;
  std::size_t required = 0;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (!args[i].default_value().has_value()) ++required;
  }
  if (inputs < 2 || required > 2) {
    return "forward takes " + std::to_string(inputs) + " input(s) (" + signature.str() + ")" +
           expected;
  }
  for (std::size_t i = 1; i <= 2; ++i) {
    if (!args[i].type()->isSubtypeOf(*c10::TensorType::get())) {
      return "forward parameter '" + args[i].name() + "' has type " + args[i].type()->str() + " (" +
             signature.str() + ")" + expected;
    }
  }
  return "";
}

// The tensor forward returned, or why `output` is not one.
Result<torch::Tensor> OutputTensor(const torch::jit::IValue& output,
                                   const std::string& batch_desc) {
  if (output.isTensor()) return output.toTensor();
  std::string msg = "forward returned " + output.tagKind() +
                    ", expected Tensor[float, B x dim] (batch " + batch_desc + ")";
  if (output.isTuple() || output.isList() || output.isGenericDict()) {
    msg += "; export a wrapper whose forward returns only the pooled embedding";
  }
  return Status::InvalidArgument(msg);
}

// Checks that forward's output `t` is a 2-D floating tensor of `rows` rows and
// `dim` columns (dim = 0: any positive number); `got` describes it.
Status CheckOutputShape(const torch::Tensor& t, std::size_t rows, std::size_t dim,
                        const std::string& got) {
  if (t.dim() != 2) return Status::InvalidArgument(got + "; expected 2-D [B x dim]");
  if (t.size(0) != static_cast<std::int64_t>(rows)) {
    return Status::InvalidArgument(got + "; expected " + std::to_string(rows) +
                                   " rows (one per text)");
  }
  if (!t.is_floating_point()) {
    return Status::InvalidArgument(got + "; expected a floating-point tensor");
  }
  if (t.size(1) == 0) return Status::InvalidArgument(got + "; expected dim > 0");
  if (dim != 0 && t.size(1) != static_cast<std::int64_t>(dim)) {
    return Status::InvalidArgument(got + "; expected dim " + std::to_string(dim) + " (as at load)");
  }
  return Status::Ok();
}

// Checks that every value of the contiguous float32 2-D tensor `t` is finite.
Status CheckOutputFinite(const torch::Tensor& t, const std::string& got) {
  const float* data = t.data_ptr<float>();
  const std::size_t cols = static_cast<std::size_t>(t.size(1));
  const std::size_t count = static_cast<std::size_t>(t.size(0)) * cols;
  for (std::size_t k = 0; k < count; ++k) {
    if (!std::isfinite(data[k])) {
      return Status::InvalidArgument(got + "; value [" + std::to_string(k / cols) + ", " +
                                     std::to_string(k % cols) + "] is " + std::to_string(data[k]) +
                                     " (expected finite values)");
    }
  }
  return Status::Ok();
}

Status CheckLoadOptions(const TorchscriptOptions& options) {
  if (options.max_len < 2) {
    return Status::InvalidArgument("torchscript: max_len must be at least 2, got " +
                                   std::to_string(options.max_len));
  }
  if (options.batch_size < 1) {
    return Status::InvalidArgument("torchscript: batch_size must be at least 1");
  }
  if (options.num_threads < 0) {
    return Status::InvalidArgument("torchscript: num_threads must be >= 0, got " +
                                   std::to_string(options.num_threads));
  }
  return Status::Ok();
}

// The encoder id: both files' hashes and the tokenisation options.
std::string EncoderId(const std::string& module_bytes, const std::string& vocab_bytes,
                      const TorchscriptOptions& options) {
  return "torchscript/v1/" + Sha256Hex(module_bytes).substr(0, kIdHashChars) + "/" +
         Sha256Hex(vocab_bytes).substr(0, kIdHashChars) +
         "/len=" + std::to_string(options.max_len) + (options.do_lower_case ? "" : "/cased");
}

WordpiecePadding PaddingOf(const TorchscriptOptions& options) {
  return options.pad_to_max_len ? WordpiecePadding::kMaxLength : WordpiecePadding::kLongest;
}

Status ModuleError(const std::string& module_path, const std::string& problem) {
  return Status::InvalidArgument(module_path + ": " + problem);
}

// Loads the TorchScript module in *module_bytes (CPU, eval mode; the bytes
// are released once loaded) and checks its forward schema.
Status LoadModule(const std::string& module_path, std::string* module_bytes,
                  torch::jit::Module* module) {
  try {
    *module = torch::jit::load(std::make_shared<BytesReadAdapter>(*module_bytes),
                               torch::Device(torch::kCPU));
    std::string().swap(*module_bytes);  // the weights now live in the module
    module->eval();
    const auto forward = module->find_method("forward");
    if (!forward) return ModuleError(module_path, "TorchScript module has no forward method");
    const std::string schema_problem = CheckForwardSchema(*forward);
    if (!schema_problem.empty()) return ModuleError(module_path, schema_problem);
  } catch (const std::exception& e) {
    return ModuleError(module_path, "not a loadable TorchScript module: " + TorchErrorSummary(e));
  }
  return Status::Ok();
}

}  // namespace

// libtorch state, kept out of the public header.
struct TorchscriptEncoder::Model {
  torch::jit::Module module;
  bool serialize_forward = true;
  std::mutex mutex;

  // Runs forward on `batch` and checks the output: a 2-D floating tensor
  // with batch.rows rows and `dim` columns (dim = 0: any positive number),
  // all finite. Returns it as a contiguous float32 CPU tensor. Messages do
  // not name the file (callers add it).
  Result<torch::Tensor> Forward(const WordpieceBatch& batch, std::size_t dim);
};

Result<torch::Tensor> TorchscriptEncoder::Model::Forward(const WordpieceBatch& batch,
                                                         std::size_t dim) {
  const std::string batch_desc = std::to_string(batch.rows) + " x " + std::to_string(batch.cols);
  try {
    torch::NoGradGuard no_grad;
    std::vector<torch::jit::IValue> inputs;
    inputs.emplace_back(ToTensor(batch.input_ids, batch.rows, batch.cols));
    inputs.emplace_back(ToTensor(batch.attention_mask, batch.rows, batch.cols));
    torch::jit::IValue output;
    {
      std::unique_lock<std::mutex> lock(mutex, std::defer_lock);
      if (serialize_forward) lock.lock();
      output = module.forward(std::move(inputs));
    }
    SCREENER_ASSIGN_OR_RETURN(torch::Tensor t, OutputTensor(output, batch_desc));
    const std::string got = "forward returned " + std::string(c10::toString(t.scalar_type())) +
                            " tensor of shape " + ShapeString(t) + " for a batch of " + batch_desc +
                            " ids";
    SCREENER_RETURN_IF_ERROR(CheckOutputShape(t, batch.rows, dim, got));
    t = t.to(torch::kCPU, torch::kFloat).contiguous();
    SCREENER_RETURN_IF_ERROR(CheckOutputFinite(t, got));
    return t;
  } catch (const std::exception& e) {
    return Status::InvalidArgument("forward failed on a batch of " + batch_desc +
                                   " ids: " + TorchErrorSummary(e));
  }
}

TorchscriptEncoder::TorchscriptEncoder(std::unique_ptr<Model> model, WordpieceTokenizer tokenizer,
                                       TorchscriptOptions options, std::string module_path)
    : model_(std::move(model)),
      tokenizer_(std::move(tokenizer)),
      options_(options),
      module_path_(std::move(module_path)) {}

TorchscriptEncoder::~TorchscriptEncoder() = default;

Result<std::unique_ptr<TorchscriptEncoder>> TorchscriptEncoder::Load(const std::string& module_path,
                                                                     const std::string& vocab_path,
                                                                     TorchscriptOptions options) {
  SCREENER_RETURN_IF_ERROR(CheckLoadOptions(options));
  // Hash, tokenise and load from the same bytes (no re-read between them).
  SCREENER_ASSIGN_OR_RETURN(std::string module_bytes, ReadFile(module_path));
  SCREENER_ASSIGN_OR_RETURN(const std::string vocab_bytes, ReadFile(vocab_path));
  const std::string id = EncoderId(module_bytes, vocab_bytes, options);
  WordpieceOptions wordpiece_options;
  wordpiece_options.do_lower_case = options.do_lower_case;
  SCREENER_ASSIGN_OR_RETURN(
      WordpieceTokenizer tokenizer,
      WordpieceTokenizer::FromVocabText(vocab_bytes, vocab_path, wordpiece_options));

  // at::set_num_threads is what torch::set_num_threads (torch/utils.h) calls.
  if (options.num_threads > 0) at::set_num_threads(options.num_threads);

  auto model = std::make_unique<Model>();
  model->serialize_forward = options.serialize_forward;
  SCREENER_RETURN_IF_ERROR(LoadModule(module_path, &module_bytes, &model->module));

  std::unique_ptr<TorchscriptEncoder> encoder(
      new TorchscriptEncoder(std::move(model), std::move(tokenizer), options, module_path));
  WordpieceEncoding empty;
  SCREENER_RETURN_IF_ERROR(encoder->ProbeEmptyText(&empty));
  SCREENER_RETURN_IF_ERROR(encoder->ProbeLongestText(empty));
  encoder->id_ = id;
  return encoder;
}

Status TorchscriptEncoder::ProbeEmptyText(WordpieceEncoding* empty) {
  SCREENER_RETURN_IF_ERROR(tokenizer_.Encode("", options_.max_len, empty));
  WordpieceBatch batch;
  tokenizer_.PackBatch({empty}, options_.max_len, PaddingOf(options_), &batch);
  Result<torch::Tensor> out = model_->Forward(batch, 0);
  if (!out.ok()) {
    return ModuleError(module_path_,
                       "load probe (1 row, \"[CLS] [SEP]\"): " + out.status().message());
  }
  dim_ = static_cast<std::size_t>(out->size(1));
  return Status::Ok();
}

Status TorchscriptEncoder::ProbeLongestText(const WordpieceEncoding& empty) const {
  const std::int64_t highest_id = static_cast<std::int64_t>(tokenizer_.vocab_size()) - 1;
  WordpieceEncoding full;
  full.input_ids.assign(options_.max_len, highest_id);
  full.input_ids.front() = tokenizer_.cls_id();
  full.input_ids.back() = tokenizer_.sep_id();
  full.attention_mask.assign(full.input_ids.size(), 1);
  std::vector<const WordpieceEncoding*> rows = {&full};
  if (options_.batch_size > 1) rows.insert(rows.begin(), &empty);
  WordpieceBatch batch;
  tokenizer_.PackBatch(rows, options_.max_len, PaddingOf(options_), &batch);
  Result<torch::Tensor> out = model_->Forward(batch, dim_);
  if (out.ok()) return Status::Ok();
  return ModuleError(
      module_path_,
      "load probe (" + std::to_string(rows.size()) + " row(s), the last of max_len " +
          std::to_string(options_.max_len) + " ids, highest vocab id " +
          std::to_string(highest_id) + "): " + out.status().message() +
          " (does the vocab belong to this model? is max_len within the model's limit?" +
          (rows.size() > 1 ? " a module that only accepts batch size 1 needs batch_size 1" : "") +
          ")");
}

Status TorchscriptEncoder::RunBatch(const WordpieceBatch& batch, float* out) const {
  Result<torch::Tensor> t = model_->Forward(batch, dim_);
  if (!t.ok()) return Status::Internal(module_path_ + ": " + t.status().message());
  const float* data = t->data_ptr<float>();
  std::copy(data, data + batch.rows * dim_, out);
  return Status::Ok();
}

Status TorchscriptEncoder::Encode(std::string_view text, float* out) const {
  WordpieceEncoding encoding;
  SCREENER_RETURN_IF_ERROR(tokenizer_.Encode(text, options_.max_len, &encoding));
  WordpieceBatch batch;
  tokenizer_.PackBatch({&encoding}, options_.max_len, PaddingOf(options_), &batch);
  return RunBatch(batch, out);
}

Status TorchscriptEncoder::EncodeBatch(const std::vector<std::string_view>& texts,
                                       std::vector<float>* out) const {
  out->assign(texts.size() * dim_, 0.0f);
  std::vector<WordpieceEncoding> encodings(texts.size());
  for (std::size_t i = 0; i < texts.size(); ++i) {
    Status s = tokenizer_.Encode(texts[i], options_.max_len, &encodings[i]);
    if (!s.ok()) return s.WithContext("text " + std::to_string(i));
  }
  // Longest first, so each batch pads to similar lengths; stable for ties.
  std::vector<std::size_t> order(texts.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return encodings[a].input_ids.size() > encodings[b].input_ids.size();
  });
  const WordpiecePadding padding = PaddingOf(options_);
  std::vector<const WordpieceEncoding*> rows;
  std::vector<float> batch_out;
  WordpieceBatch batch;
  for (std::size_t begin = 0; begin < order.size(); begin += options_.batch_size) {
    const std::size_t end = std::min(order.size(), begin + options_.batch_size);
    rows.clear();
    for (std::size_t k = begin; k < end; ++k) rows.push_back(&encodings[order[k]]);
    tokenizer_.PackBatch(rows, options_.max_len, padding, &batch);
    batch_out.resize(batch.rows * dim_);
    SCREENER_RETURN_IF_ERROR(RunBatch(batch, batch_out.data()));
    for (std::size_t k = begin; k < end; ++k) {
      std::copy_n(batch_out.data() + (k - begin) * dim_, dim_, out->data() + order[k] * dim_);
    }
  }
  return Status::Ok();
}

}  // namespace screener
