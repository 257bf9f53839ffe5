#include "screener/models/response_space.h"

#include <cmath>

#include "binary_io.h"

namespace screener {
namespace {
constexpr std::string_view kMagic = "SCRSCAL1";
}

ResponseScaler ResponseScaler::Fit(const std::vector<float>& data, std::size_t dim) {
  ResponseScaler s;
  s.mean_.assign(dim, 0.0);
  s.sd_.assign(dim, 1.0);
  const std::size_t rows = dim ? data.size() / dim : 0;
  if (rows == 0) return s;
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < dim; ++j) s.mean_[j] += data[i * dim + j];
  for (double& m : s.mean_) m /= static_cast<double>(rows);
  std::vector<double> var(dim, 0.0);
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < dim; ++j) {
      const double d = data[i * dim + j] - s.mean_[j];
      var[j] += d * d;
    }
  for (std::size_t j = 0; j < dim; ++j) s.sd_[j] = std::sqrt(var[j] / static_cast<double>(rows));
  return s;
}

void ResponseScaler::Apply(float* v) const {
  for (std::size_t j = 0; j < mean_.size(); ++j)
    v[j] = sd_[j] > 0 ? static_cast<float>((v[j] - mean_[j]) / sd_[j]) : 0.0f;
}

std::string ResponseScaler::Serialize() const {
  binary_io::Writer w(kMagic);
  w.Array(mean_);
  w.Array(sd_);
  return w.Take();
}

Result<ResponseScaler> ResponseScaler::Deserialize(std::string_view bytes) {
  binary_io::Reader r(bytes, kMagic);
  ResponseScaler s;
  if (!r.ok() || !r.Array(&s.mean_) || !r.Array(&s.sd_) || !r.at_end() ||
      s.mean_.size() != s.sd_.size())
    return Status::Corruption("response scaler: truncated or not a scaler file");
  for (std::size_t j = 0; j < s.mean_.size(); ++j)
    if (!std::isfinite(s.mean_[j]) || !std::isfinite(s.sd_[j]) || s.sd_[j] < 0)
      return Status::Corruption("response scaler: bad statistics in dimension " +
                                std::to_string(j));
  return s;
}

std::vector<float> EncodedCorpus::ParticipantMean(
    std::size_t p, const std::vector<std::size_t>& conversations) const {
  std::vector<double> sum(dim, 0.0);
  std::size_t n = 0;
  const EncodedParticipant& part = participants[p];
  auto add = [&](const EncodedConversation& c) {
    for (const EncodedTurn& t : c.turns) {
      if (!t.answered) continue;
      const float* v = vector(t.row);
      for (std::size_t j = 0; j < dim; ++j) sum[j] += v[j];
      ++n;
    }
  };
  if (conversations.empty()) {
    for (const auto& c : part.conversations) add(c);
  } else {
    for (std::size_t c : conversations) add(part.conversations[c]);
  }
  std::vector<float> out(dim, 0.0f);
  if (n)
    for (std::size_t j = 0; j < dim; ++j) out[j] = static_cast<float>(sum[j] / n);
  return out;
}

Matrix EncodedCorpus::Means(const std::vector<std::size_t>& ps) const {
  Matrix m(ps.size(), dim);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const std::vector<float> v = ParticipantMean(ps[i]);
    for (std::size_t j = 0; j < dim; ++j) m.at(i, j) = v[j];
  }
  return m;
}

std::vector<int> EncodedCorpus::Labels(const std::vector<std::size_t>& ps) const {
  std::vector<int> y;
  y.reserve(ps.size());
  for (std::size_t p : ps) y.push_back(participants[p].label);
  return y;
}

void EncodedCorpus::SimulatorData(std::size_t p, const std::vector<std::size_t>& conversations,
                                  std::vector<std::size_t>* questions,
                                  std::vector<float>* targets) const {
  questions->clear();
  targets->clear();
  const EncodedParticipant& part = participants[p];
  auto add = [&](const EncodedConversation& c) {
    for (const EncodedTurn& t : c.turns) {
      if (!t.answered) continue;
      questions->push_back(t.question);
      targets->insert(targets->end(), vector(t.row), vector(t.row) + dim);
    }
  };
  if (conversations.empty()) {
    for (const auto& c : part.conversations) add(c);
  } else {
    for (std::size_t c : conversations) add(part.conversations[c]);
  }
}

Result<EncodedCorpus> EncodeCorpus(const Corpus& corpus, const Encoder& encoder,
                                   const std::function<void(std::size_t, std::size_t)>& progress) {
  EncodedCorpus out;
  out.encoder_id = encoder.id();
  out.dim = encoder.dim();
  std::size_t total = 0;
  for (const auto& p : corpus.participants) {
    if (!p.label) continue;
    for (const auto& c : p.conversations)
      for (const auto& t : c.turns) total += t.answered ? 1 : 0;
  }
  std::size_t done = 0;
  for (const auto& p : corpus.participants) {
    if (!p.label) {
      ++out.unlabelled_skipped;
      continue;
    }
    EncodedParticipant ep;
    ep.id = p.id;
    ep.label = *p.label == Label::kMCI ? 1 : 0;
    std::size_t answered = 0;
    for (const auto& c : p.conversations) {
      EncodedConversation ec;
      ec.id = c.id;
      std::vector<std::string_view> texts;
      for (const auto& t : c.turns) {
        EncodedTurn et;
        et.question = t.question;
        et.answered = t.answered;
        if (t.answered) {
          et.row = out.vectors.size() / out.dim + texts.size();
          texts.push_back(t.response);
        }
        ec.turns.push_back(et);
      }
      std::vector<float> vecs;
      if (Status s = encoder.EncodeBatch(texts, &vecs); !s.ok())
        return Status(s.code(), "encoding participant " + p.id + ", conversation " + c.id + ": " +
                                    s.message());
      out.vectors.insert(out.vectors.end(), vecs.begin(), vecs.end());
      answered += texts.size();
      done += texts.size();
      ep.conversations.push_back(std::move(ec));
    }
    if (progress) progress(done, total);
    if (answered) out.participants.push_back(std::move(ep));
  }
  if (out.participants.empty())
    return Status::InvalidArgument("corpus has no labelled participant with an answered turn");
  out.scaler = ResponseScaler::Fit(out.vectors, out.dim);
  for (std::size_t i = 0; i < out.vectors.size() / out.dim; ++i)
    out.scaler.Apply(out.vectors.data() + i * out.dim);
  return out;
}

}  // namespace screener
