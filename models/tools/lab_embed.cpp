#include <cstdio>

#include "models/eval/baselines.h"
#include "models/text/fasttext_encoder.h"
#include "models/tools/lab_flags.h"

namespace screener {
namespace {

int RunEmbedTrain(const std::string& corpus_dir, const std::string& out, int split_index,
                  const SplitOptions& splits, bool quiet, const std::string& catalogue) {
  auto cat = LoadCatalogue(catalogue);
  if (!cat.ok()) return Fail(cat.status());
  auto corpus = LoadCorpus(corpus_dir, *cat);
  if (!corpus.ok()) return Fail(corpus.status());
  std::vector<std::string> texts;
  if (split_index < 0) {
    for (const auto& p : corpus->participants)
      for (const auto& c : p.conversations)
        for (const auto& t : c.turns)
          if (t.answered) texts.push_back(t.response);
  } else {
    if (!corpus->has_labels)
      return Fail(Status::InvalidArgument(corpus_dir + ": --split needs labels.csv"));
    auto data = CollectParticipantTexts(*corpus);
    if (!data.ok()) return Fail(data.status());
    auto sp = StratifiedShuffleSplits(data->labels, splits);
    if (!sp.ok()) return Fail(sp.status());
    if (split_index >= static_cast<int>(sp->size()))
      return Fail(Status::InvalidArgument("--split " + std::to_string(split_index) +
                                          " out of range (0.." + std::to_string(sp->size() - 1) +
                                          ")"));
    for (std::size_t p : (*sp)[static_cast<std::size_t>(split_index)].train)
      texts.insert(texts.end(), data->texts[p].begin(), data->texts[p].end());
  }
  FasttextTrainOptions o;
  o.seed = splits.seed;
  ProgressBar bar("fasttext", quiet);
  o.progress = [&](double f) { bar.Update(static_cast<long long>(f * 1000), 1000); };
  auto enc = FasttextEncoder::Train(texts, o, out);
  if (!enc.ok()) return Fail(enc.status());
  std::printf("wrote %s (%s, dim %zu, %zu training texts)\n", out.c_str(), (*enc)->id().c_str(),
              (*enc)->dim(), texts.size());
  return kExitOk;
}

}  // namespace

// `embed` has one subcommand, `train`; the returned command is `embed train`.
LabCommand AddEmbedCommand(CLI::App* app, const std::string* catalogue) {
  struct Args {
    std::string corpus, out;
    int split = -1;
    bool quiet = false;
    SplitOptions splits;
  };
  auto a = std::make_shared<Args>();
  auto* emb = app->add_subcommand("embed", "word-vector models");
  emb->require_subcommand(1);
  auto* emb_train = emb->add_subcommand("train", "train fastText skipgram vectors on a corpus");
  emb_train->add_option("--corpus", a->corpus, "imported corpus directory")->required();
  emb_train->add_option("--out", a->out, "model .bin to write")->required();
  emb_train->add_option("--split", a->split,
                        "train on the training side of this split only (default: all responses)");
  emb_train->add_flag("--quiet", a->quiet, "no progress");
  AddSplitFlags(emb_train, &a->splits);
  return {emb_train, [a, catalogue] {
            return RunEmbedTrain(a->corpus, a->out, a->split, a->splits, a->quiet, *catalogue);
          }};
}

}  // namespace screener
