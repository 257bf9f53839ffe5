#include "models/learn/response_space.h"

#include <cmath>

namespace screener {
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
