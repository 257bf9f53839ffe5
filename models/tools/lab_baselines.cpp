#include <cstdio>
#include <iostream>

#include "models/eval/baselines.h"
#include "models/eval/report.h"
#include "models/tools/lab_flags.h"

namespace screener {
namespace {

struct BaselinesArgs {
  std::string corpus, out, encoders = "counts,lexical,fasttext", classifiers, cache_dir;
  EncoderFlags files;
  SplitOptions splits;
  int threads = 2;
  bool quiet = false, json = false;
};

int RunBaselinesCommand(const BaselinesArgs& a, const std::string& catalogue) {
  auto cat = LoadCatalogue(catalogue);
  if (!cat.ok()) return Fail(cat.status());
  auto corpus = LoadLabelledCorpus(a.corpus, *cat);
  if (!corpus.ok()) return Fail(corpus.status());
  BaselinesOptions o;
  for (const std::string& k : SplitList(a.encoders)) o.encoders.push_back(a.files.Spec(k));
  if (!a.classifiers.empty()) o.classifiers = SplitList(a.classifiers);
  o.splits = a.splits;
  o.threads = a.threads;
  o.cache_dir = a.cache_dir;
  ProgressBar encoding("encoding", a.quiet);
  o.encode_progress = [&](std::size_t done, std::size_t total) {
    encoding.Update(static_cast<long long>(done), static_cast<long long>(total));
  };
  ProgressBar bar("baselines", a.quiet);
  o.progress = [&](int done, int total) { bar.Update(done, total); };
  const auto t0 = std::chrono::steady_clock::now();
  auto doc = RunBaselines(*corpus, *cat, o);
  if (!doc.ok()) return Fail(doc.status());
  Status st = WriteFileAtomically(a.out, doc->ToJson());
  if (!st.ok()) return Fail(st);
  std::fprintf(stderr, "wrote %s in %.1f s\n", a.out.c_str(), SecondsSince(t0));
  if (a.json) {
    std::cout << doc->ToJson();
  } else if (!a.quiet) {
    std::cout << RenderBaselinesMarkdown(*doc);
  }
  return kExitOk;
}

}  // namespace

LabCommand AddBaselinesCommand(CLI::App* app, const std::string* catalogue) {
  auto ba = std::make_shared<BaselinesArgs>();
  auto* bl = app->add_subcommand("baselines", "the supervised baselines (the method's Table 1)");
  bl->add_option("--corpus", ba->corpus, "imported corpus directory with labels.csv")->required();
  bl->add_option("--out", ba->out, "results JSON to write")->required();
  bl->add_option("--encoders", ba->encoders,
                 "comma-separated: counts,lexical,fasttext,torchscript");
  bl->add_option("--classifiers", ba->classifiers,
                 "comma-separated (default lr_l1,svm_l1,svm_l2,rf,mlp)");
  bl->add_option("--threads", ba->threads, "worker threads over splits")->check(CLI::Range(1, 64));
  bl->add_option("--cache-dir", ba->cache_dir, "on-disk vector cache for encoders that do not fit");
  bl->add_flag("--quiet", ba->quiet, "no progress and no table on stdout");
  bl->add_flag("--json", ba->json, "print the results document instead of the table");
  ba->files.Add(bl);
  AddSplitFlags(bl, &ba->splits);
  return {bl, [ba, catalogue] { return RunBaselinesCommand(*ba, *catalogue); }};
}

}  // namespace screener
