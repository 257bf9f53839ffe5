#include "models/tools/lab_cli.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "common/catalogue.h"
#include "common/corpus.h"
#include "common/hash.h"
#include "common/importer.h"
#include "common/progress.h"
#include "common/question_mapper.h"
#include "common/random.h"
#include "models/cohort/synthetic_cohort.h"
#include "models/eval/agent_eval.h"
#include "models/eval/baselines.h"
#include "models/eval/report.h"
#include "models/runtime/bundle.h"
#include "models/text/encoder_factory.h"
#include "models/text/fasttext_encoder.h"
#include "models/torchscript/any_encoder.h"
#include "models/trainer/bundle_writer.h"

namespace screener {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

int Fail(const Status& s) {
  std::cerr << "screener-lab: error: " << s.message() << "\n";
  return kExitFailure;
}

Result<QuestionCatalogue> LoadCatalogue(const std::string& path) {
  return QuestionCatalogue::Load(path.empty() ? DefaultCataloguePath() : path);
}

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ---------------------------------------------------------------- import
struct ImportArgs {
  std::vector<std::string> inputs;
  std::string out, labels, speakers, pattern, catalogue;
  bool skip_bad = false, verbatim = false, json = false;
  double threshold = QuestionMapperOptions{}.threshold;
};

int RunImport(const ImportArgs& a) {
  auto cat = LoadCatalogue(a.catalogue);
  if (!cat.ok()) return Fail(cat.status());
  ImportOptions o;
  o.inputs = a.inputs;
  o.labels_path = a.labels;
  o.participant_pattern = a.pattern;
  o.skip_bad = a.skip_bad;
  o.chat.verbatim = a.verbatim;
  o.mapper.threshold = a.threshold;
  if (!a.speakers.empty()) {
    Status s = ParseSpeakerRoles(a.speakers, &o.speakers);
    if (!s.ok()) return Fail(s);
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto report = ImportCorpus(*cat, o, a.out);
  if (!report.ok()) return Fail(report.status());
  const double secs = SecondsSince(t0);
  if (a.json) {
    std::cout << report->ToJson(o, *cat);
    return kExitOk;
  }
  const ImportReport& r = *report;
  std::printf("imported %d files into %s in %.2f s\n", r.files, a.out.c_str(), secs);
  std::printf("  participants %d, conversations %d, questions %lld (answered %lld)\n",
              r.participants, r.conversations, static_cast<long long>(r.turns),
              static_cast<long long>(r.answered_turns));
  std::printf(
      "  mapped %lld, below threshold -> unspecified %lld, ids given %lld, mean score %.3f\n",
      static_cast<long long>(r.mapped), static_cast<long long>(r.below_threshold),
      static_cast<long long>(r.given_question_ids), r.mean_score);
  if (!r.labels.empty()) {
    std::printf("  labels:");
    for (const auto& [l, n] : r.labels) std::printf(" %s %d", l.c_str(), n);
    std::printf("\n");
  }
  if (!r.skipped.empty()) {
    std::printf("  skipped %zu problems (--skip-bad); see import-report.json:\n", r.skipped.size());
    for (std::size_t i = 0; i < r.skipped.size() && i < 10; ++i) {
      const auto& p = r.skipped[i];
      std::printf("    %s%s: %s\n", p.file.c_str(),
                  p.line ? (":" + std::to_string(p.line)).c_str() : "", p.problem.c_str());
    }
  }
  return kExitOk;
}

// ---------------------------------------------------------------- synth
struct SynthArgs {
  std::string out, catalogue;
  SynthOptions options;
  bool json = false;
};

nlohmann::ordered_json SummaryJson(const SynthSummary& s) {
  return {{"participants", s.participants},
          {"mci", s.mci},
          {"nl", s.nl},
          {"conversations", s.conversations},
          {"question_turns", s.question_turns},
          {"min_turns_per_conversation", s.min_turns_per_conversation},
          {"max_turns_per_conversation", s.max_turns_per_conversation}};
}

int RunSynth(const SynthArgs& a) {
  auto cat = LoadCatalogue(a.catalogue);
  if (!cat.ok()) return Fail(cat.status());
  const auto t0 = std::chrono::steady_clock::now();
  auto summary = WriteSyntheticCohort(*cat, a.options, a.out);
  if (!summary.ok()) return Fail(summary.status());
  if (a.json) {
    auto j = SummaryJson(*summary);
    j["seed"] = a.options.seed;
    j["seconds"] = SecondsSince(t0);
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  const SynthSummary& s = *summary;
  std::printf("wrote synthetic cohort (seed %llu, generator v%d) to %s in %.2f s\n",
              static_cast<unsigned long long>(a.options.seed), kSyntheticCohortVersion,
              a.out.c_str(), SecondsSince(t0));
  std::printf("  participants %d (MCI %d, NL %d), conversations %d, question turns %lld\n",
              s.participants, s.mci, s.nl, s.conversations,
              static_cast<long long>(s.question_turns));
  return kExitOk;
}

// ---------------------------------------------------------------- summary
int RunSummary(const std::string& dir, const std::string& catalogue, bool json) {
  auto cat = LoadCatalogue(catalogue);
  if (!cat.ok()) return Fail(cat.status());
  auto corpus = LoadCorpus(dir, *cat);
  if (!corpus.ok()) return Fail(corpus.status());
  int mci = 0, nl = 0, unlabelled = 0, conversations = 0;
  long long turns = 0, answered = 0, words = 0;
  std::vector<std::size_t> per_conv;
  std::vector<long long> per_category(kCategoryCount, 0);
  for (const auto& p : corpus->participants) {
    if (!p.label)
      ++unlabelled;
    else if (*p.label == Label::kMCI)
      ++mci;
    else
      ++nl;
    for (const auto& c : p.conversations) {
      ++conversations;
      per_conv.push_back(c.turns.size());
      for (const auto& t : c.turns) {
        ++turns;
        ++per_category[static_cast<std::size_t>(cat->question(t.question).category)];
        if (!t.answered) continue;
        ++answered;
        bool in_word = false;
        for (char ch : t.response) {
          bool sp = ch == ' ';
          if (!sp && !in_word) ++words;
          in_word = !sp;
        }
      }
    }
  }
  std::sort(per_conv.begin(), per_conv.end());
  const std::size_t median = per_conv.empty() ? 0 : per_conv[per_conv.size() / 2];
  const int n = static_cast<int>(corpus->participants.size());
  if (json) {
    nlohmann::ordered_json j = {
        {"corpus", dir},
        {"transcripts_sha256", corpus->transcripts_sha256},
        {"participants", n},
        {"mci", mci},
        {"nl", nl},
        {"unlabelled", unlabelled},
        {"conversations", conversations},
        {"turns", turns},
        {"answered_turns", answered},
        {"median_turns_per_conversation", median},
        {"max_turns_per_conversation", per_conv.empty() ? 0 : per_conv.back()},
        {"mean_words_per_answer", answered ? double(words) / answered : 0.0}};
    nlohmann::ordered_json cats;
    for (std::size_t c = 0; c < kCategoryCount; ++c)
      cats[std::string(CategoryName(static_cast<Category>(c)))] = per_category[c];
    j["turns_per_category"] = cats;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::printf("corpus %s (transcripts sha256 %.12s)\n", dir.c_str(),
              corpus->transcripts_sha256.c_str());
  std::printf("  participants %d: MCI %d, NL %d, unlabelled %d\n", n, mci, nl, unlabelled);
  std::printf("  conversations %d (%.2f per participant), turns %lld (answered %lld)\n",
              conversations, n ? double(conversations) / n : 0.0, turns, answered);
  std::printf("  turns per conversation: median %zu, max %zu; words per answer: mean %.1f\n",
              median, per_conv.empty() ? std::size_t{0} : per_conv.back(),
              answered ? double(words) / answered : 0.0);
  std::printf("  turns by category:");
  for (std::size_t c = 0; c < kCategoryCount; ++c)
    if (per_category[c])
      std::printf(" %s %lld", std::string(CategoryName(static_cast<Category>(c))).c_str(),
                  per_category[c]);
  std::printf("\n");
  return kExitOk;
}

// ---------------------------------------------------------------- mapping-eval
int RunMappingEval(const std::string& labelled, const std::string& catalogue, double threshold,
                   bool sweep, bool json) {
  auto cat = LoadCatalogue(catalogue);
  if (!cat.ok()) return Fail(cat.status());
  auto text = ReadFile(labelled);
  if (!text.ok()) return Fail(text.status());
  std::vector<std::pair<std::string, std::size_t>> items;
  std::size_t pos = 0, line_no = 0;
  while (pos < text->size()) {
    std::size_t end = text->find('\n', pos);
    if (end == std::string::npos) end = text->size();
    std::string line = text->substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = labelled + ":" + std::to_string(line_no) + ": ";
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("text") || !j.contains("question_id") ||
        !j["text"].is_string() || !j["question_id"].is_string())
      return Fail(
          Status::InvalidArgument(where + "expected {\"text\": ..., \"question_id\": ...}"));
    auto q = cat->IndexOf(j["question_id"].get<std::string>());
    if (!q) return Fail(Status::InvalidArgument(where + "unknown question_id"));
    items.emplace_back(j["text"].get<std::string>(), *q);
  }
  if (items.empty()) return Fail(Status::InvalidArgument(labelled + ": no items"));
  std::vector<double> thresholds = {threshold};
  if (sweep) {
    thresholds.clear();
    for (int t = 5; t <= 60; t += 5) thresholds.push_back(t / 100.0);
  }
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (double th : thresholds) {
    QuestionMapperOptions mo;
    mo.threshold = th;
    QuestionMapper mapper(*cat, mo);
    int correct = 0, correct_unspec = 0, n_unspec = 0;
    for (const auto& [t, q] : items) {
      bool unspec = cat->question(q).category == Category::kUnspecified;
      bool ok = mapper.Map(t).question == q;
      correct += ok;
      n_unspec += unspec;
      correct_unspec += ok && unspec;
    }
    const double acc = double(correct) / items.size();
    rows.push_back({{"threshold", th},
                    {"items", items.size()},
                    {"top1_accuracy", acc},
                    {"unspecified_items", n_unspec},
                    {"unspecified_correct", correct_unspec}});
    if (!json)
      std::printf("threshold %.2f: top-1 accuracy %.4f (%d/%zu); unspecified %d/%d\n", th, acc,
                  correct, items.size(), correct_unspec, n_unspec);
  }
  if (json) std::cout << rows.dump(2) << "\n";
  return kExitOk;
}

// ---------------------------------------------------------------- encoders
// Flags naming the files behind an encoder, shared by baselines and features.
struct EncoderFlags {
  std::string fasttext_bin, model, vocab, lexical_categories;
  EncoderSpec Spec(const std::string& kind) const {
    EncoderSpec s;
    s.kind = kind;
    s.fasttext_bin = fasttext_bin;
    s.torchscript_module = model;
    s.torchscript_vocab = vocab;
    s.lexical_categories = lexical_categories;
    return s;
  }
  void Add(CLI::App* cmd) {
    cmd->add_option("--fasttext-bin", fasttext_bin,
                    "fasttext: a trained .bin (default: train on each training split)");
    cmd->add_option("--model", model, "torchscript: module file (.pt)");
    cmd->add_option("--vocab", vocab, "torchscript: WordPiece vocab.txt");
    cmd->add_option("--lexical-categories", lexical_categories,
                    "lexical: word-category file (default schema/lexical-categories.json)");
  }
};

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos <= s.size()) {
    std::size_t c = s.find(',', pos);
    if (c == std::string::npos) c = s.size();
    if (c > pos) out.push_back(s.substr(pos, c - pos));
    pos = c + 1;
  }
  return out;
}

Result<Corpus> LoadLabelledCorpus(const std::string& dir, const QuestionCatalogue& cat) {
  SCREENER_ASSIGN_OR_RETURN(Corpus corpus, LoadCorpus(dir, cat));
  if (!corpus.has_labels)
    return Status::InvalidArgument(dir + ": no labels.csv (import with --labels)");
  return corpus;
}

// ---------------------------------------------------------------- baselines
struct BaselinesArgs {
  std::string corpus, out, encoders = "counts,lexical,fasttext", classifiers, cache_dir;
  EncoderFlags files;
  SplitOptions splits;
  int threads = 2;
  bool quiet = false;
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
  if (!a.quiet) std::cout << RenderBaselinesMarkdown(*doc);
  return kExitOk;
}

// ---------------------------------------------------------------- features
int RunFeatures(const std::string& corpus_dir, const std::string& encoder,
                const EncoderFlags& files, const std::string& out, const std::string& splits_out,
                const SplitOptions& splits, int fit_split, const std::string& catalogue) {
  auto cat = LoadCatalogue(catalogue);
  if (!cat.ok()) return Fail(cat.status());
  auto corpus = LoadLabelledCorpus(corpus_dir, *cat);
  if (!corpus.ok()) return Fail(corpus.status());
  auto data = CollectParticipantTexts(*corpus);
  if (!data.ok()) return Fail(data.status());
  EncoderSpec spec = files.Spec(encoder);
  // Kinds that fit are fitted on every labelled participant (a feature
  // export), or with --fit-split K on the training side of split K only, which
  // reproduces what `baselines` feeds its classifiers on that split.
  std::vector<std::string> all_texts;
  if (fit_split < 0) {
    for (const auto& t : data->texts) all_texts.insert(all_texts.end(), t.begin(), t.end());
  } else {
    auto sp = StratifiedShuffleSplits(data->labels, splits);
    if (!sp.ok()) return Fail(sp.status());
    if (fit_split >= static_cast<int>(sp->size()))
      return Fail(Status::InvalidArgument("--fit-split " + std::to_string(fit_split) +
                                          " out of range (0.." + std::to_string(sp->size() - 1) +
                                          ")"));
    for (std::size_t p : (*sp)[static_cast<std::size_t>(fit_split)].train)
      all_texts.insert(all_texts.end(), data->texts[p].begin(), data->texts[p].end());
  }
  std::string tmpl = (std::filesystem::temp_directory_path() / "screener-features-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) return Fail(Status::IOError("cannot create a temporary directory"));
  spec.work_dir = tmpl;
  // The fitting seed `baselines` derives for this encoder kind on split K.
  const std::uint64_t fit_seed =
      fit_split < 0 ? splits.seed
                    : DeriveSeed(DeriveSeed(splits.seed, static_cast<std::uint64_t>(fit_split)),
                                 Fnv1a64(encoder));
  auto enc = MakeAnyEncoder(spec, all_texts, fit_seed);
  std::error_code ec;
  if (!enc.ok()) {
    std::filesystem::remove_all(tmpl, ec);
    return Fail(enc.status());
  }
  std::vector<std::size_t> all(data->ids.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  auto m = ParticipantMeans(*data, **enc, all);
  std::filesystem::remove_all(tmpl, ec);
  if (!m.ok()) return Fail(m.status());
  std::string csv = "participant,label";
  for (const std::string& n : (*enc)->dimension_names()) csv += "," + n;
  csv += "\n";
  char buf[32];
  for (std::size_t p = 0; p < all.size(); ++p) {
    csv += data->ids[p] + (data->labels[p] ? ",MCI" : ",NL");
    for (std::size_t d = 0; d < m->cols; ++d) {
      std::snprintf(buf, sizeof(buf), ",%.9g", m->at(p, d));
      csv += buf;
    }
    csv += "\n";
  }
  Status st = WriteFileAtomically(out, csv);
  if (!st.ok()) return Fail(st);
  std::printf("wrote %s: %zu participants x %zu dimensions of %s\n", out.c_str(), all.size(),
              m->cols, (*enc)->id().c_str());
  if (!splits_out.empty()) {
    auto sp = StratifiedShuffleSplits(data->labels, splits);
    if (!sp.ok()) return Fail(sp.status());
    nlohmann::ordered_json j;
    j["format"] = "screener-splits";
    j["version"] = 1;
    j["seed"] = splits.seed;
    j["test_fraction"] = splits.test_fraction;
    j["participants"] = data->ids;
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const Split& s : *sp) {
      nlohmann::ordered_json tr = nlohmann::ordered_json::array(),
                             te = nlohmann::ordered_json::array();
      for (std::size_t i : s.train) tr.push_back(data->ids[i]);
      for (std::size_t i : s.test) te.push_back(data->ids[i]);
      list.push_back({{"train", tr}, {"test", te}});
    }
    j["splits"] = list;
    st = WriteFileAtomically(splits_out, j.dump(2) + "\n");
    if (!st.ok()) return Fail(st);
    std::printf("wrote %s: %zu splits\n", splits_out.c_str(), sp->size());
  }
  return kExitOk;
}

// ---------------------------------------------------------------- report
int RunReport(const std::string& results, const std::string& out, const std::string& markdown) {
  auto text = ReadFile(results);
  if (!text.ok()) return Fail(text.status());
  // An evaluation document (screener-lab evaluate) or a baselines result.
  auto report = RenderResultsText(*text);
  if (!report.ok()) return Fail(report.status().WithContext(results));
  Status st = WriteFileAtomically(out, report->html);
  if (!st.ok()) return Fail(st);
  std::printf("wrote %s\n", out.c_str());
  if (!markdown.empty()) {
    st = WriteFileAtomically(markdown, report->markdown);
    if (!st.ok()) return Fail(st);
    std::printf("wrote %s\n", markdown.c_str());
  }
  return kExitOk;
}

// ---------------------------------------------------------------- embed train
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

// ---------------------------------------------------------------- agent
// Flags shared by `evaluate` and `train`: a profile, then overrides.
struct AgentArgs {
  std::string profile = "default", encoder = "lexical", classifier, masking, summary;
  EncoderFlags files;
  int max_turns = 0, episodes = -1, threads = 2, sim_hidden = 0, dqn_hidden = 0;
  int pretrain_updates = -1;
  double gamma = -1;
  bool allow_repeats = false, no_policy_mask = false, sequential = false, quiet = false;

  void Add(CLI::App* cmd) {
    cmd->add_option("--profile", profile, "quick (tests), default, or paper (the paper's sizes)");
    cmd->add_option("--encoder", encoder,
                    "response encoder (one that does not fit: lexical, "
                    "torchscript, fasttext with --fasttext-bin)");
    files.Add(cmd);
    cmd->add_option("--classifier", classifier, "lr_l1 (default), svm_l1 or svm_l2");
    cmd->add_option("--masking", masking, "additive (default) or multiplicative (the paper's)");
    cmd->add_option("--summary-column", summary,
                    "simulator summary in the state: greeting (default) or first");
    cmd->add_option("--max-turns", max_turns, "turn budget T (default 35)")
        ->check(CLI::Range(1, 200));
    cmd->add_option("--episodes", episodes, "exploration episodes per training participant (M)")
        ->check(CLI::Range(0, 100000));
    cmd->add_option("--pretrain-updates", pretrain_updates, "Q updates on corpus episodes")
        ->check(CLI::Range(0, 10000000));
    cmd->add_option("--gamma", gamma, "discount")->check(CLI::Range(0.0, 1.0));
    cmd->add_option("--simulator-hidden", sim_hidden, "simulator hidden units")
        ->check(CLI::Range(1, 4096));
    cmd->add_option("--dqn-hidden", dqn_hidden, "Q-network hidden units")
        ->check(CLI::Range(1, 4096));
    cmd->add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 64));
    cmd->add_flag("--allow-repeats", allow_repeats,
                  "let the agent ask a question twice (the paper)");
    cmd->add_flag("--no-policy-mask", no_policy_mask, "do not mask confirmation/clarification");
    cmd->add_flag("--sequential", sequential,
                  "train participant by participant (Algorithm 1's order) instead of interleaved");
    cmd->add_flag("--quiet", quiet, "no progress");
  }

  Result<AgentPipelineOptions> Build(std::uint64_t seed) const {
    SCREENER_ASSIGN_OR_RETURN(AgentPipelineOptions o, PipelineProfile(profile));
    o.encoder = files.Spec(encoder);
    o.seed = seed;
    o.threads = threads;
    if (!classifier.empty()) o.classifier = classifier;
    if (!masking.empty()) {
      SCREENER_ASSIGN_OR_RETURN(o.dqn.masking, ParseMasking(masking));
    }
    if (summary == "first") {
      o.summary = SummaryColumn::kFirst;
    } else if (!summary.empty() && summary != "greeting") {
      return Status::InvalidArgument("--summary-column must be greeting or first, got '" + summary +
                                     "'");
    }
    if (max_turns > 0) o.environment.max_turns = max_turns;
    if (episodes >= 0) o.dqn.episodes_per_participant = episodes;
    if (pretrain_updates >= 0) o.dqn.pretrain_updates = pretrain_updates;
    if (gamma >= 0) o.dqn.gamma = gamma;
    if (sim_hidden > 0) o.simulator.hidden = sim_hidden;
    if (dqn_hidden > 0) o.dqn.hidden = dqn_hidden;
    o.environment.no_repeat = !allow_repeats;
    o.environment.policy_mask = !no_policy_mask;
    o.dqn.interleave = !sequential;
    return o;
  }
};

Result<std::vector<int>> ParseIntList(const std::string& s, const char* flag) {
  std::vector<int> out;
  for (const std::string& part : SplitList(s)) {
    try {
      std::size_t used = 0;
      const int v = std::stoi(part, &used);
      if (used != part.size() || v < 1) throw std::invalid_argument(part);
      out.push_back(v);
    } catch (const std::exception&) {
      return Status::InvalidArgument(std::string(flag) + ": '" + part +
                                     "' is not a positive integer");
    }
  }
  return out;
}

struct EvaluateArgs {
  std::string corpus, out, ks, rl_budgets;
  AgentArgs agent;
  SplitOptions splits;
};

int RunEvaluateCommand(const EvaluateArgs& a, const std::string& catalogue) {
  auto cat = LoadCatalogue(catalogue);
  if (!cat.ok()) return Fail(cat.status());
  auto corpus = LoadLabelledCorpus(a.corpus, *cat);
  if (!corpus.ok()) return Fail(corpus.status());
  EvaluationOptions o;
  auto po = a.agent.Build(a.splits.seed);
  if (!po.ok()) return Fail(po.status());
  o.pipeline = *po;
  o.splits = a.splits;
  if (o.pipeline.profile == "quick") {
    o.ks = {1, 3, 5, 10};
    o.rl_budgets = {5, 10};
  }
  if (a.agent.max_turns > 0) {
    std::vector<int> ks;
    for (int k : o.ks)
      if (k < a.agent.max_turns) ks.push_back(k);
    ks.push_back(a.agent.max_turns);
    o.ks = ks;
  }
  if (!a.ks.empty()) {
    auto ks = ParseIntList(a.ks, "--ks");
    if (!ks.ok()) return Fail(ks.status());
    o.ks = *ks;
  }
  if (!a.rl_budgets.empty()) {
    auto b = ParseIntList(a.rl_budgets, "--rl-budgets");
    if (!b.ok()) return Fail(b.status());
    o.rl_budgets = *b;
  }
  std::map<std::string, std::unique_ptr<ProgressBar>> bars;
  o.progress = [&](const std::string& stage, int done, int total) {
    auto& bar = bars[stage];
    if (!bar) bar = std::make_unique<ProgressBar>(stage, a.agent.quiet);
    bar->Update(done, total);
    if (done == total) bar.reset();
  };
  const auto t0 = std::chrono::steady_clock::now();
  auto doc = RunEvaluation(*corpus, *cat, o);
  bars.clear();
  if (!doc.ok()) return Fail(doc.status());
  Status st = WriteFileAtomically(a.out, doc->ToJson());
  if (!st.ok()) return Fail(st);
  std::fprintf(stderr, "wrote %s in %.1f s\n", a.out.c_str(), SecondsSince(t0));
  if (!a.agent.quiet) std::cout << RenderEvaluationMarkdown(*doc);
  return kExitOk;
}

struct TrainArgs {
  std::string corpus, out;
  AgentArgs agent;
  std::uint64_t seed = SplitOptions{}.seed;
  bool force = false;
};

int RunTrainCommand(const TrainArgs& a, const std::string& catalogue) {
  auto cat = LoadCatalogue(catalogue);
  if (!cat.ok()) return Fail(cat.status());
  auto corpus = LoadLabelledCorpus(a.corpus, *cat);
  if (!corpus.ok()) return Fail(corpus.status());
  auto po = a.agent.Build(a.seed);
  if (!po.ok()) return Fail(po.status());
  std::map<std::string, std::unique_ptr<ProgressBar>> bars;
  BundleTrainOptions o;
  o.pipeline = *po;
  o.overwrite = a.force;
  o.progress = [&](const std::string& stage, int done, int total) {
    auto& bar = bars[stage];
    if (!bar) bar = std::make_unique<ProgressBar>(stage, a.agent.quiet);
    bar->Update(done, total);
    if (done == total) bar.reset();
  };
  o.agent_progress = [&](const TrainProgress& p) {
    auto& bar = bars["agent"];
    if (!bar) bar = std::make_unique<ProgressBar>("agent", a.agent.quiet);
    char extra[128];
    std::snprintf(extra, sizeof extra, "%.1f ep/s, return %.0f, accuracy %.2f, eps %.2f",
                  p.episodes_per_second, p.mean_return, p.accuracy, p.epsilon);
    bar->SetSuffix(extra);
    bar->Update(p.episodes_done, p.episodes_total);
    if (p.episodes_done == p.episodes_total) bar.reset();
  };
  const auto t0 = std::chrono::steady_clock::now();
  auto manifest = TrainBundle(*corpus, *cat, a.corpus, a.out, o);
  bars.clear();
  if (!manifest.ok()) return Fail(manifest.status());
  std::fprintf(stderr, "wrote bundle %s in %.1f s\n", a.out.c_str(), SecondsSince(t0));
  if (!a.agent.quiet) std::cout << manifest->ToJson();
  return kExitOk;
}

int RunLab(int argc, char** argv) {
  CLI::App app{"screener-lab: offline tool of the Screener MCI screening service"};
  app.require_subcommand(1);
  std::string catalogue;
  app.add_option("--catalogue", catalogue, "question catalogue (default: schema/questions.json)");

  ImportArgs ia;
  auto* imp =
      app.add_subcommand("import", "import JSONL / CHAT transcripts into a corpus directory");
  imp->add_option("inputs", ia.inputs, "JSONL or .cha files, or directories of them")->required();
  imp->add_option("--out", ia.out, "corpus directory to write")->required();
  imp->add_option("--labels", ia.labels, "labels.csv (participant,label with MCI or NL)");
  imp->add_option("--speakers", ia.speakers,
                  "CHAT speaker roles, e.g. MOT=interviewer,CHI=participant,COL=other "
                  "(default INV=interviewer,PAR=participant)");
  imp->add_option("--participant-pattern", ia.pattern,
                  "regex whose first group of a CHAT file stem is the participant id");
  imp->add_option("--threshold", ia.threshold, "question-mapping similarity threshold")
      ->check(CLI::Range(0.0, 1.0));
  imp->add_flag("--skip-bad", ia.skip_bad, "skip bad lines and report them instead of failing");
  imp->add_flag("--verbatim", ia.verbatim, "CHAT: keep retraced words and original forms");
  imp->add_flag("--json", ia.json, "print the import report as JSON");

  SynthArgs sa;
  auto* syn = app.add_subcommand("synth", "generate the synthetic cohort");
  syn->add_option("--out", sa.out, "corpus directory to write")->required();
  syn->add_option("--seed", sa.options.seed, "seed of all randomness");
  syn->add_option("--participants", sa.options.participants, "number of participants")
      ->check(CLI::PositiveNumber);
  syn->add_option("--mci-fraction", sa.options.mci_fraction, "fraction of participants with MCI")
      ->check(CLI::Range(0.0, 1.0));
  syn->add_flag("--with-question-ids", sa.options.with_question_ids,
                "write the true question_id on interviewer lines");
  syn->add_flag("--json", sa.json, "print the summary as JSON");

  std::string corpus_dir;
  bool summary_json = false;
  auto* sum = app.add_subcommand("summary", "summarise an imported corpus directory");
  sum->add_option("--corpus", corpus_dir, "corpus directory")->required();
  sum->add_flag("--json", summary_json, "print JSON");

  std::string labelled;
  double threshold = QuestionMapperOptions{}.threshold;
  bool sweep = false, eval_json = false;
  auto* me = app.add_subcommand("mapping-eval",
                                "top-1 accuracy of question mapping on a labelled JSONL set");
  me->add_option("--labelled", labelled, "JSONL of {\"text\", \"question_id\"}")->required();
  me->add_option("--threshold", threshold, "similarity threshold")->check(CLI::Range(0.0, 1.0));
  me->add_flag("--sweep", sweep, "evaluate thresholds 0.05..0.60");
  me->add_flag("--json", eval_json, "print JSON");

  auto add_split_flags = [](CLI::App* cmd, SplitOptions* o) {
    cmd->add_option("--seed", o->seed, "seed of the splits and of all training");
    cmd->add_option("--splits", o->splits, "number of stratified shuffle splits")
        ->check(CLI::Range(1, 1000));
    cmd->add_option("--test-fraction", o->test_fraction, "share of participants tested per split")
        ->check(CLI::Range(0.05, 0.95));
  };

  BaselinesArgs ba;
  auto* bl = app.add_subcommand("baselines", "the supervised baselines (the method's Table 1)");
  bl->add_option("--corpus", ba.corpus, "imported corpus directory with labels.csv")->required();
  bl->add_option("--out", ba.out, "results JSON to write")->required();
  bl->add_option("--encoders", ba.encoders, "comma-separated: counts,lexical,fasttext,torchscript");
  bl->add_option("--classifiers", ba.classifiers,
                 "comma-separated (default lr_l1,svm_l1,svm_l2,rf,mlp)");
  bl->add_option("--threads", ba.threads, "worker threads over splits")->check(CLI::Range(1, 64));
  bl->add_option("--cache-dir", ba.cache_dir, "on-disk vector cache for encoders that do not fit");
  bl->add_flag("--quiet", ba.quiet, "no progress and no table on stdout");
  ba.files.Add(bl);
  add_split_flags(bl, &ba.splits);

  std::string f_corpus, f_encoder, f_out, f_splits_out;
  EncoderFlags f_files;
  SplitOptions f_splits;
  auto* fe = app.add_subcommand("features", "participant-level feature matrix as CSV");
  fe->add_option("--corpus", f_corpus, "imported corpus directory with labels.csv")->required();
  fe->add_option("--encoder", f_encoder, "counts, lexical, fasttext or torchscript")->required();
  fe->add_option("--out", f_out, "features.csv to write")->required();
  fe->add_option("--splits-out", f_splits_out, "also write the split indices (JSON)");
  int f_fit_split = -1;
  fe->add_option("--fit-split", f_fit_split,
                 "fit counts/fasttext on the training side of this split only (as baselines does)");
  f_files.Add(fe);
  add_split_flags(fe, &f_splits);

  std::string r_results, r_out, r_md;
  auto* rep = app.add_subcommand("report", "render results as a self-contained HTML page");
  rep->add_option("--results", r_results, "results JSON (from baselines or evaluate)")->required();
  rep->add_option("--out", r_out, "HTML file to write")->required();
  rep->add_option("--markdown", r_md, "also write Markdown");

  std::string e_corpus, e_out;
  int e_split = -1;
  bool e_quiet = false;
  SplitOptions e_splits;
  auto* emb = app.add_subcommand("embed", "word-vector models");
  emb->require_subcommand(1);
  auto* emb_train = emb->add_subcommand("train", "train fastText skipgram vectors on a corpus");
  emb_train->add_option("--corpus", e_corpus, "imported corpus directory")->required();
  emb_train->add_option("--out", e_out, "model .bin to write")->required();
  emb_train->add_option("--split", e_split,
                        "train on the training side of this split only (default: all responses)");
  emb_train->add_flag("--quiet", e_quiet, "no progress");
  add_split_flags(emb_train, &e_splits);

  EvaluateArgs ev;
  auto* eva =
      app.add_subcommand("evaluate", "the agent's evaluation (the method's Tables 1, 4, 5)");
  eva->add_option("--corpus", ev.corpus, "imported corpus directory with labels.csv")->required();
  eva->add_option("--out", ev.out, "results JSON to write")->required();
  eva->add_option("--ks", ev.ks, "comma-separated numbers of questions k");
  eva->add_option("--rl-budgets", ev.rl_budgets,
                  "budgets T to train rl_T agents for (default: every k)");
  ev.agent.Add(eva);
  add_split_flags(eva, &ev.splits);

  TrainArgs tr;
  auto* trn = app.add_subcommand("train", "train the screening bundle on every participant");
  trn->add_option("--corpus", tr.corpus, "imported corpus directory with labels.csv")->required();
  trn->add_option("--out", tr.out, "bundle directory to write")->required();
  trn->add_option("--seed", tr.seed, "seed of all training");
  trn->add_flag("--force", tr.force, "replace an existing bundle directory");
  tr.agent.Add(trn);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  ia.catalogue = catalogue;
  sa.catalogue = catalogue;
  if (*imp) return RunImport(ia);
  if (*syn) return RunSynth(sa);
  if (*sum) return RunSummary(corpus_dir, catalogue, summary_json);
  if (*me) return RunMappingEval(labelled, catalogue, threshold, sweep, eval_json);
  if (*bl) return RunBaselinesCommand(ba, catalogue);
  if (*fe)
    return RunFeatures(f_corpus, f_encoder, f_files, f_out, f_splits_out, f_splits, f_fit_split,
                       catalogue);
  if (*rep) return RunReport(r_results, r_out, r_md);
  if (*eva) return RunEvaluateCommand(ev, catalogue);
  if (*trn) return RunTrainCommand(tr, catalogue);
  if (*emb_train) return RunEmbedTrain(e_corpus, e_out, e_split, e_splits, e_quiet, catalogue);
  return kExitUsage;
}

}  // namespace screener
