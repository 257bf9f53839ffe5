#include "models/cohort/synthetic_cohort.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "models/cohort/synth_generator.h"
#include "models/cohort/synth_interview.h"
#include "models/cohort/synth_model.h"
#include "models/cohort/synth_participant.h"
#include "models/cohort/synth_rng.h"

namespace screener {
namespace {

using synth::Conversation;
using synth::kNone;
using synth::Model;
using synth::Participant;
using synth::Rng;

// Conversation length: question turns (greeting and goodbye included) from a
// mixture of log-normals: 88% median 37 (sigma 0.2), 12% median 75 (0.3).
constexpr double kLongConversationShare = 0.12;
// Stream of the alt profile's answer engine, derived from the cohort seed.
constexpr std::uint64_t kAltAnswerStream = 0x616c74;  // "alt"

// The alt profile's own view of a conversation: what the MCI participant
// said under alt (for retelling and "say again"), kept apart from the
// default answers that steer the interview.
struct AltMemory {
  std::vector<Conversation::Said> memory;
  std::size_t memory_next = 0;
  std::string prev_first_clause;
};

// ---------------------------------------------------------------------------
// The generator: participants in order, each with 2-4 conversations of topic
// blocks, every line streamed to `on_line`.
// ---------------------------------------------------------------------------
class Generator {
 public:
  Generator(const Model& model, const SynthOptions& options,
            const std::function<void(const TranscriptLine&)>& on_line)
      : model_(model),
        cat_(*model.cat),
        options_(options),
        on_line_(on_line),
        rng_(options.seed),
        interview_(model, &rng_, YieldProfile::kDefault),
        alt_rng_(DeriveSeed(options.seed, kAltAnswerStream)),
        alt_interview_(model, &alt_rng_, YieldProfile::kAlt) {}

  SynthSummary Run(std::map<std::string, Label>* labels, std::string* truth_people);
  // Collects each participant as drawn, before its conversations (may be null).
  void set_captured(std::vector<Participant>* captured) { captured_ = captured; }

 private:
  std::vector<bool> AssignLabels();
  void RunParticipant(Participant* p, std::string* truth);
  int RunConversation(Participant* p, int index, nlohmann::ordered_json* truth);
  int DrawTarget();
  void Greet(Participant* p, Conversation* c);
  std::vector<int> BlockOrder();
  void RunBlock(int block, Participant* p, Conversation* c, int target);
  std::vector<int> ChooseItems(int block, const Participant& p, const Conversation& c);
  void Ask(std::size_t q, Participant* p, Conversation* c, bool after_topical);
  std::string AltAnswer(std::size_t q, Participant* p, const Conversation& before);
  void FollowUps(int block, Participant* p, Conversation* c, int target);
  std::size_t PickConfirmation(int block, const Conversation& c);
  std::size_t PickClarification(int block);
  void CountConversation();
  void Emit(Speaker speaker, std::string text, std::string_view question_id);

  const Model& model_;
  const QuestionCatalogue& cat_;
  const SynthOptions& options_;
  const std::function<void(const TranscriptLine&)>& on_line_;
  Rng rng_;
  synth::Interview interview_;
  Rng alt_rng_;  // draws only the alt profile's answers, so the interview flow is unchanged
  synth::Interview alt_interview_;
  AltMemory alt_;
  std::vector<Participant>* captured_ = nullptr;
  TranscriptLine line_;
  int turns_ = 0;  // question turns in the current conversation
  SynthSummary summary_;
};

void Generator::Emit(Speaker speaker, std::string text, std::string_view question_id) {
  line_.turn += 1;
  line_.speaker = speaker;
  line_.text = std::move(text);
  if (options_.with_question_ids && speaker == Speaker::kInterviewer) {
    line_.question_id.assign(question_id);
  } else {
    line_.question_id.clear();
  }
  if (on_line_) on_line_(line_);
  ++summary_.lines;
  if (speaker == Speaker::kParticipant) {
    int words = line_.text.empty() ? 0 : 1;
    for (char ch : line_.text) words += ch == ' ';
    summary_.participant_words += words;
  }
}

// The alt profile's answer: drawn from its own engine on a copy of the
// conversation as it was before the default answer (whose draws keep the main
// engine's stream, and so the interview, as under the default profile).
std::string Generator::AltAnswer(std::size_t q, Participant* p, const Conversation& before) {
  Conversation c = before;
  c.memory = std::move(alt_.memory);
  c.memory_next = alt_.memory_next;
  c.prev_first_clause = std::move(alt_.prev_first_clause);
  std::string answer = alt_interview_.Answer(q, p, &c);
  alt_.memory = std::move(c.memory);
  alt_.memory_next = c.memory_next;
  alt_.prev_first_clause = std::move(c.prev_first_clause);
  return answer;
}

void Generator::Ask(std::size_t q, Participant* p, Conversation* c, bool after_topical) {
  Emit(Speaker::kInterviewer, interview_.Question(q, p, c, after_topical), cat_.question(q).id);
  const bool alt = options_.yield_profile == YieldProfile::kAlt && p->label == Label::kMCI;
  std::optional<Conversation> before;
  if (alt) before = *c;
  std::string answer = interview_.Answer(q, p, c);
  if (alt) answer = AltAnswer(q, p, *before);
  Emit(Speaker::kParticipant, std::move(answer), {});
  ++turns_;
}

std::size_t Generator::PickConfirmation(int block, const Conversation& c) {
  using synth::kActivityBlock, synth::kTravelBlock, synth::kSocialBlock;
  const synth::NamedQuestions& n = model_.q;
  std::vector<std::size_t> options;
  if (n.is_that_right != kNone && rng_.Bernoulli(0.4)) options.push_back(n.is_that_right);
  if (n.went_to_place != kNone && !c.last_place.empty() &&
      (block == kActivityBlock || block == kTravelBlock || block == kSocialBlock))
    options.push_back(n.went_to_place);
  if (n.still_do != kNone && (block == kActivityBlock || block == synth::kHobbiesBlock))
    options.push_back(n.still_do);
  if (n.had_good_time != kNone && (block == kActivityBlock || block == kTravelBlock ||
                                   block == kSocialBlock || block == synth::kEntertainmentBlock))
    options.push_back(n.had_good_time);
  if (options.empty()) options = model_.confirmations;
  return rng_.Pick(options);
}

std::size_t Generator::PickClarification(int block) {
  const synth::NamedQuestions& n = model_.q;
  std::vector<std::size_t> options;
  for (std::size_t q : {n.say_again, n.elaborate, n.what_mean})
    if (q != kNone) options.push_back(q);
  if (n.what_makes != kNone && (block == synth::kPictureBlock || block == synth::kSocialBlock))
    options.push_back(n.what_makes);
  if (n.why_do != kNone && block == synth::kActivityBlock) options.push_back(n.why_do);
  if (options.empty()) options = model_.clarifications;
  return rng_.Pick(options);
}

void Generator::FollowUps(int block, Participant* p, Conversation* c, int target) {
  if (turns_ >= target - 1) return;
  const double u = rng_.Uniform();
  if (u < 0.22) {
    if (model_.follow_up[block] != kNone) Ask(model_.follow_up[block], p, c, true);
  } else if (u < 0.29 && !model_.confirmations.empty()) {
    Ask(PickConfirmation(block, *c), p, c, true);
  } else if (u < 0.35 && !model_.clarifications.empty()) {
    Ask(PickClarification(block), p, c, true);
  } else if (u < 0.37 && model_.health != kNone) {
    Ask(model_.health, p, c, true);
  } else if (u < 0.39 && model_.general != kNone) {
    Ask(model_.general, p, c, true);
  }
}

// The block's questions for this round, in asking order.
std::vector<int> Generator::ChooseItems(int block, const Participant& p, const Conversation& c) {
  const auto& items = model_.blocks[block];
  std::vector<int> chosen;
  std::vector<bool> picked(items.size(), false);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const synth::PlanItem& it = items[i];
    if (it.needs_item >= 0 && !picked[it.needs_item]) continue;
    if (block == synth::kPetsBlock && !p.has_pet &&
        (it.question == model_.q.pet_name || it.question == model_.q.how_long_pet))
      continue;
    if (block == synth::kPictureBlock && it.question == model_.q.how_many_fit && c.picture &&
        c.picture->capacity_hi == 0)
      continue;
    if (rng_.Bernoulli(it.p)) {
      picked[i] = true;
      chosen.push_back(static_cast<int>(i));
    }
  }
  if (chosen.empty()) chosen.push_back(0);
  // Light shuffling: the picture questions after the first are asked in any
  // order; elsewhere neighbours swap with probability 0.25.
  if (block == synth::kPictureBlock && chosen.size() > 2) {
    std::vector<int> rest(chosen.begin() + 1, chosen.end());
    rng_.Shuffle(&rest);
    std::copy(rest.begin(), rest.end(), chosen.begin() + 1);
  } else {
    for (std::size_t i = 1; i + 1 < chosen.size(); ++i)
      if (items[chosen[i + 1]].needs_item < 0 && rng_.Bernoulli(0.25))
        std::swap(chosen[i], chosen[i + 1]);
  }
  return chosen;
}

void Generator::RunBlock(int block, Participant* p, Conversation* c, int target) {
  const auto& items = model_.blocks[block];
  if (items.empty()) return;
  const std::vector<int> chosen = ChooseItems(block, *p, *c);
  // Slot context of earlier blocks does not carry over.
  c->asked_activity.clear();
  c->asked_hobby.clear();
  c->asked_show.clear();
  c->asked_place.clear();
  c->asked_place_been = false;
  c->asked_member = nullptr;
  for (int k : chosen) {
    if (turns_ >= target - 1) return;
    Ask(items[k].question, p, c, true);
    FollowUps(block, p, c, target);
  }
}

// Target number of question turns (greeting and goodbye included).
int Generator::DrawTarget() {
  const double median = rng_.Bernoulli(kLongConversationShare) ? 75.0 : 37.0;
  const double sigma = median > 50 ? 0.30 : 0.20;
  return std::clamp(static_cast<int>(std::lround(rng_.LogNormal(std::log(median), sigma))), 12,
                    160);
}

// Turn 0: a greeting; sometimes a second, different greetings question.
void Generator::Greet(Participant* p, Conversation* c) {
  std::vector<double> gw;
  for (const auto& g : model_.greetings) gw.push_back(g.second);
  const std::size_t first = model_.greetings[rng_.Categorical(gw.data(), gw.size())].first;
  Ask(first, p, c, false);
  if (rng_.Bernoulli(0.5) && model_.second_greetings.size() > 1) {
    std::size_t second = first;
    while (second == first) second = rng_.Pick(model_.second_greetings);
    Ask(second, p, c, true);
  }
}

// Topic blocks of the first round: tech first (0.75), activity next (0.65),
// the rest shuffled.
std::vector<int> Generator::BlockOrder() {
  using namespace synth;  // NOLINT(google-build-using-namespace): block names
  std::vector<int> order;
  std::vector<int> rest = {kPictureBlock, kOccupationBlock, kHobbiesBlock,
                           kFamilyBlock,  kTravelBlock,     kEntertainmentBlock,
                           kSocialBlock,  kLivingBlock,     kPetsBlock};
  rng_.Shuffle(&rest);
  const bool tech_first = rng_.Bernoulli(0.75);
  if (tech_first) order.push_back(kTechBlock);
  if (rng_.Bernoulli(0.65)) {
    order.push_back(kActivityBlock);
  } else {
    rest.insert(rest.begin() + static_cast<std::ptrdiff_t>(rng_.Index(3)), kActivityBlock);
  }
  if (!tech_first)
    rest.insert(rest.begin() + static_cast<std::ptrdiff_t>(rng_.Index(rest.size() + 1)),
                kTechBlock);
  order.insert(order.end(), rest.begin(), rest.end());
  return order;
}

void Generator::CountConversation() {
  summary_.conversations += 1;
  summary_.question_turns += turns_;
  if (summary_.min_turns_per_conversation == 0 || turns_ < summary_.min_turns_per_conversation)
    summary_.min_turns_per_conversation = turns_;
  summary_.max_turns_per_conversation = std::max(summary_.max_turns_per_conversation, turns_);
}

int Generator::RunConversation(Participant* p, int index, nlohmann::ordered_json* truth) {
  using namespace synth;  // NOLINT(google-build-using-namespace): block names
  Conversation c;
  c.day_factor = DrawDayFactor(&rng_);
  alt_ = AltMemory();
  line_.conversation = p->id + "-C" + std::to_string(index + 1);
  line_.turn = 0;
  turns_ = 0;
  const int target = DrawTarget();
  Greet(p, &c);
  std::vector<int> order = BlockOrder();
  for (int round = 0; round < 20 && turns_ < target - 1; ++round) {
    if (round > 0) {
      order = {kPictureBlock,  kOccupationBlock,    kHobbiesBlock, kFamilyBlock, kTravelBlock,
               kActivityBlock, kEntertainmentBlock, kSocialBlock,  kLivingBlock};
      rng_.Shuffle(&order);
    }
    for (int b : order) {
      if (turns_ >= target - 1) break;
      if (b == kPictureBlock) ShowPicture(&rng_, *model_.lex, p, &c);
      RunBlock(b, p, &c, target);
    }
  }
  if (model_.scheduling != kNone && rng_.Bernoulli(0.3)) Ask(model_.scheduling, p, &c, true);
  Ask(model_.goodbye, p, &c, true);
  CountConversation();
  if (truth) {
    nlohmann::ordered_json j;
    j["id"] = line_.conversation;
    j["question_turns"] = turns_;
    j["day_factor"] = synth::Round4(c.day_factor);
    j["pictures"] = c.pictures;
    truth->push_back(std::move(j));
  }
  return turns_;
}

void Generator::RunParticipant(Participant* p, std::string* truth) {
  MakeParticipant(&rng_, *model_.lex, p);
  if (captured_) captured_->push_back(*p);
  static constexpr double kConvWeights[] = {0.35, 0.50, 0.15};  // 2, 3, 4 conversations
  const int conversations = 2 + static_cast<int>(rng_.Categorical(kConvWeights));
  line_.participant = p->id;
  nlohmann::ordered_json convs = nlohmann::ordered_json::array();
  for (int k = 0; k < conversations; ++k) RunConversation(p, k, truth ? &convs : nullptr);
  if (!truth) return;
  nlohmann::ordered_json j = synth::ParticipantTruth(*p);
  j["conversations"] = std::move(convs);
  // Serialised now (indented as an element of "participants") so that no
  // document of the whole cohort is held in memory.
  const std::string text = j.dump(2);
  if (!truth->empty()) truth->append(",\n");
  truth->append("    ");
  for (char ch : text) {
    truth->push_back(ch);
    if (ch == '\n') truth->append("    ");
  }
}

// MCI for the first round(n x fraction) indices of a seeded shuffle.
std::vector<bool> Generator::AssignLabels() {
  const int n = options_.participants;
  const int mci = static_cast<int>(std::lround(n * options_.mci_fraction));
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order[i] = i;
  rng_.Shuffle(&order);
  std::vector<bool> is_mci(static_cast<std::size_t>(n), false);
  for (int i = 0; i < mci; ++i) is_mci[order[i]] = true;
  summary_.participants = n;
  summary_.mci = mci;
  summary_.nl = n - mci;
  return is_mci;
}

SynthSummary Generator::Run(std::map<std::string, Label>* labels, std::string* truth_people) {
  summary_.yield_profile = options_.yield_profile;
  const std::vector<bool> is_mci = AssignLabels();
  for (int i = 0; i < options_.participants; ++i) {
    Participant p;
    p.id = SyntheticParticipantId(i, options_.participants);
    p.label = is_mci[i] ? Label::kMCI : Label::kNL;
    RunParticipant(&p, truth_people);
    if (labels) (*labels)[p.id] = p.label;
  }
  return summary_;
}

nlohmann::ordered_json SummaryJson(const SynthSummary& s) {
  nlohmann::ordered_json j;
  if (s.yield_profile != YieldProfile::kDefault)
    j["yield_profile"] = YieldProfileName(s.yield_profile);
  j["participants"] = s.participants;
  j["mci"] = s.mci;
  j["nl"] = s.nl;
  j["conversations"] = s.conversations;
  j["question_turns"] = s.question_turns;
  j["lines"] = s.lines;
  j["participant_words"] = s.participant_words;
  j["min_turns_per_conversation"] = s.min_turns_per_conversation;
  j["max_turns_per_conversation"] = s.max_turns_per_conversation;
  return j;
}

// Buffered, fsync'ed writer to a temporary file renamed over the target.
class AtomicStreamFile {
 public:
  explicit AtomicStreamFile(std::string path) : path_(std::move(path)) {
    tmp_ = path_ + ".tmp-" + std::to_string(::getpid());
    fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) error_ = tmp_ + ": cannot create: " + std::strerror(errno);
    buffer_.reserve(kBuffer + 4096);
  }
  ~AtomicStreamFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(tmp_.c_str());
  }
  void Append(std::string_view s) {
    if (!error_.empty()) return;
    buffer_.append(s);
    if (buffer_.size() >= kBuffer) Flush();
  }
  Status Commit() {
    Flush();
    if (error_.empty() && ::fsync(fd_) != 0)
      error_ = tmp_ + ": fsync failed: " + std::strerror(errno);
    if (fd_ >= 0 && ::close(fd_) != 0 && error_.empty())
      error_ = tmp_ + ": close failed: " + std::strerror(errno);
    fd_ = -1;
    if (!error_.empty()) return Status::IOError(error_);
    if (::rename(tmp_.c_str(), path_.c_str()) != 0)
      return Status::IOError(path_ + ": rename failed: " + std::strerror(errno));
    committed_ = true;
    return Status::Ok();
  }

 private:
  void Flush() {
    std::size_t off = 0;
    while (error_.empty() && off < buffer_.size()) {
      const ssize_t n = ::write(fd_, buffer_.data() + off, buffer_.size() - off);
      if (n < 0) {
        if (errno == EINTR) continue;
        error_ = tmp_ + ": write failed: " + std::strerror(errno);
        break;
      }
      off += static_cast<std::size_t>(n);
    }
    buffer_.clear();
  }

  static constexpr std::size_t kBuffer = 1 << 20;
  std::string path_, tmp_, error_;
  int fd_ = -1;
  bool committed_ = false;
  std::string buffer_;
};

Result<SynthOptions> ReadTruthOptions(const nlohmann::json& truth) {
  if (!truth.is_object() || truth.value("format", "") != "screener-synthetic-truth")
    return Status::InvalidArgument("truth.json: \"format\" is not \"screener-synthetic-truth\"");
  if (truth.value("generator_version", 0) != kSyntheticCohortVersion)
    return Status::InvalidArgument("truth.json: generator_version is not " +
                                   std::to_string(kSyntheticCohortVersion));
  const auto it = truth.find("options");
  if (it == truth.end() || !it->is_object())
    return Status::InvalidArgument("truth.json: no \"options\" object");
  const nlohmann::json& o = *it;
  SynthOptions out;
  if (!o.contains("seed") || !o["seed"].is_number_unsigned() || !o.contains("participants") ||
      !o["participants"].is_number_integer() || !o.contains("mci_fraction") ||
      !o["mci_fraction"].is_number())
    return Status::InvalidArgument(
        "truth.json: options.seed, options.participants or options.mci_fraction missing or "
        "mistyped");
  out.seed = o["seed"].get<std::uint64_t>();
  out.participants = o["participants"].get<int>();
  out.mci_fraction = o["mci_fraction"].get<double>();
  out.with_question_ids = o.value("with_question_ids", false);
  const std::string profile = o.value("yield_profile", "default");
  const std::optional<YieldProfile> yp = ParseYieldProfile(profile);
  if (!yp) return Status::InvalidArgument("truth.json: options.yield_profile '" + profile + "'");
  out.yield_profile = *yp;
  SCREENER_RETURN_IF_ERROR(ValidateSynthOptions(out));
  return out;
}

nlohmann::ordered_json OptionsJson(const SynthOptions& options) {
  nlohmann::ordered_json opts;
  opts["seed"] = options.seed;
  opts["participants"] = options.participants;
  opts["mci_fraction"] = options.mci_fraction;
  opts["with_question_ids"] = options.with_question_ids;
  if (options.yield_profile != YieldProfile::kDefault)
    opts["yield_profile"] = YieldProfileName(options.yield_profile);
  return opts;
}

// truth.json: the same layout as dump(2) of the whole document with
// "participants" (already serialised) last.
std::string TruthJson(const QuestionCatalogue& catalogue, const SynthOptions& options,
                      const SynthSummary& summary, const std::string& people) {
  nlohmann::ordered_json truth;
  truth["format"] = "screener-synthetic-truth";
  truth["generator_version"] = kSyntheticCohortVersion;
  truth["note"] =
      "Generation parameters and latent traits of the synthetic cohort, for auditing the "
      "generator only. Learning code must never read this file.";
  truth["options"] = OptionsJson(options);
  truth["catalogue_sha256"] = catalogue.content_hash();
  truth["reference_year"] = synth::kReferenceYear;
  truth["summary"] = SummaryJson(summary);
  std::string out = truth.dump(2);
  out.resize(out.size() - 2);  // "\n}"
  out.append(",\n  \"participants\": [\n");
  out.append(people);
  out.append("\n  ]\n}\n");
  return out;
}

}  // namespace

namespace synth {
std::vector<Participant> CohortParticipants(const Model& model, const SynthOptions& options) {
  std::vector<Participant> out;
  const std::function<void(const TranscriptLine&)> no_output;  // outlives gen (held by reference)
  Generator gen(model, options, no_output);
  gen.set_captured(&out);
  gen.Run(nullptr, nullptr);
  return out;
}
}  // namespace synth

std::string_view YieldProfileName(YieldProfile profile) {
  return profile == YieldProfile::kAlt ? "alt" : "default";
}

std::optional<YieldProfile> ParseYieldProfile(std::string_view name) {
  if (name == "default") return YieldProfile::kDefault;
  if (name == "alt") return YieldProfile::kAlt;
  return std::nullopt;
}

std::string SyntheticParticipantId(int index, int participants) {
  const std::string num = std::to_string(index + 1);
  const std::size_t width = std::max<std::size_t>(3, std::to_string(participants).size());
  return "S" + std::string(width > num.size() ? width - num.size() : 0, '0') + num;
}

Status ValidateSynthOptions(const SynthOptions& o) {
  if (o.participants < 1)
    return Status::InvalidArgument("synthetic cohort: participants must be >= 1, got " +
                                   std::to_string(o.participants));
  if (!(o.mci_fraction >= 0.0 && o.mci_fraction <= 1.0))
    return Status::InvalidArgument("synthetic cohort: mci_fraction must be in [0, 1], got " +
                                   std::to_string(o.mci_fraction));
  return Status::Ok();
}

Result<SynthSummary> GenerateCohort(const QuestionCatalogue& catalogue, const SynthOptions& options,
                                    const std::function<void(const TranscriptLine&)>& on_line,
                                    std::map<std::string, Label>* labels, std::string* truth_json) {
  SCREENER_RETURN_IF_ERROR(ValidateSynthOptions(options));
  if (catalogue.size() == 0)
    return Status::InvalidArgument("synthetic cohort: the catalogue is empty");
  SCREENER_ASSIGN_OR_RETURN(Model model, synth::BuildModel(catalogue));
  if (labels) labels->clear();
  std::string people;
  Generator gen(model, options, on_line);
  SynthSummary summary = gen.Run(labels, truth_json ? &people : nullptr);
  if (truth_json) *truth_json = TruthJson(catalogue, options, summary, people);
  return summary;
}

Result<SynthSummary> WriteSyntheticCohort(const QuestionCatalogue& catalogue,
                                          const SynthOptions& options, const std::string& dir) {
  SCREENER_RETURN_IF_ERROR(ValidateSynthOptions(options));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::IOError(dir + ": cannot create directory: " + ec.message());
  AtomicStreamFile transcripts(dir + "/transcripts.jsonl");
  std::string line;
  std::map<std::string, Label> labels;
  std::string truth;
  auto summary = GenerateCohort(
      catalogue, options,
      [&](const TranscriptLine& l) {
        line = FormatTranscriptLine(l);
        line.push_back('\n');
        transcripts.Append(line);
      },
      &labels, &truth);
  if (!summary.ok()) return summary.status();
  SCREENER_RETURN_IF_ERROR(transcripts.Commit());
  SCREENER_RETURN_IF_ERROR(WriteFileAtomically(dir + "/labels.csv", FormatLabels(labels)));
  SCREENER_RETURN_IF_ERROR(WriteFileAtomically(dir + "/truth.json", truth));
  return summary;
}

Result<SynthOptions> SynthOptionsFromTruth(std::string_view truth_json) {
  const nlohmann::json truth = nlohmann::json::parse(truth_json, nullptr, false);
  if (truth.is_discarded()) return Status::InvalidArgument("truth.json: not JSON");
  return ReadTruthOptions(truth);
}

}  // namespace screener
