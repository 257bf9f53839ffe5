#include "models/cohort/synthetic_panel.h"

#include <cmath>

#include "common/hash.h"
#include "models/cohort/synth_generator.h"
#include "models/cohort/synth_interview.h"
#include "models/cohort/synth_model.h"
#include "models/cohort/synth_participant.h"
#include "models/cohort/synth_rng.h"

namespace screener {

struct SyntheticPanel::State {
  synth::Model model;
  SynthOptions options;
  std::uint64_t seed = 0;  // of the answer draws
  std::vector<synth::Participant> participants;
  std::vector<std::string> ids;
};

namespace {

Result<std::shared_ptr<SyntheticPanel::State>> NewState(const QuestionCatalogue& catalogue,
                                                        const SynthOptions& options,
                                                        std::uint64_t seed) {
  SCREENER_RETURN_IF_ERROR(ValidateSynthOptions(options));
  if (catalogue.size() == 0)
    return Status::InvalidArgument("synthetic panel: the catalogue is empty");
  auto state = std::make_shared<SyntheticPanel::State>();
  SCREENER_ASSIGN_OR_RETURN(state->model, synth::BuildModel(catalogue));
  state->options = options;
  state->seed = seed;
  return state;
}

// Fresh participants: labels from stream 0 of `seed`, participant i from
// stream i + 1.
std::vector<synth::Participant> DrawFresh(const synth::Lexicon& lex, double mci_fraction,
                                          std::uint64_t seed, int count) {
  synth::Rng labels_rng(DeriveSeed(seed, 0));
  std::vector<int> order(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) order[i] = i;
  labels_rng.Shuffle(&order);
  const int mci = static_cast<int>(std::lround(count * mci_fraction));
  std::vector<synth::Participant> out(static_cast<std::size_t>(count));
  for (int i = 0; i < mci; ++i) out[order[i]].label = Label::kMCI;
  for (int i = 0; i < count; ++i) {
    out[i].id = SyntheticParticipantId(i, count);
    out[i].id[0] = 'F';
    synth::Rng rng(DeriveSeed(seed, static_cast<std::uint64_t>(i) + 1));
    synth::MakeParticipant(&rng, lex, &out[i]);
  }
  return out;
}

}  // namespace

Result<SyntheticPanel> SyntheticPanel::FromCohort(const QuestionCatalogue& catalogue,
                                                  const SynthOptions& options) {
  SCREENER_ASSIGN_OR_RETURN(auto state, NewState(catalogue, options, options.seed));
  state->participants = synth::CohortParticipants(state->model, options);
  for (const auto& p : state->participants) state->ids.push_back(p.id);
  return SyntheticPanel(std::move(state));
}

Result<SyntheticPanel> SyntheticPanel::Fresh(const QuestionCatalogue& catalogue,
                                             const SynthOptions& options, std::uint64_t seed,
                                             int count) {
  if (count < 1)
    return Status::InvalidArgument("synthetic panel: count must be >= 1, got " +
                                   std::to_string(count));
  SCREENER_ASSIGN_OR_RETURN(auto state, NewState(catalogue, options, seed));
  state->participants = DrawFresh(*state->model.lex, options.mci_fraction, seed, count);
  for (const auto& p : state->participants) state->ids.push_back(p.id);
  return SyntheticPanel(std::move(state));
}

const std::vector<std::string>& SyntheticPanel::ids() const { return state_->ids; }

std::vector<double> SyntheticPanel::QuestionWeights() const {
  const synth::Model& m = state_->model;
  std::vector<double> w;
  for (std::size_t q = 0; q < m.intent_of_question.size(); ++q)
    w.push_back(m.Weight(m.IntentOf(q), state_->options.yield_profile));
  return w;
}

Result<Label> SyntheticPanel::LabelOf(std::string_view participant_id) const {
  for (const auto& p : state_->participants)
    if (p.id == participant_id) return p.label;
  return Status::NotFound("synthetic panel: no participant '" + std::string(participant_id) + "'");
}

Result<SyntheticReply> SyntheticPanel::Answer(std::string_view participant_id,
                                              std::string_view question_id, int turn) const {
  const State& s = *state_;
  std::size_t index = 0;
  while (index < s.ids.size() && s.ids[index] != participant_id) ++index;
  if (index == s.ids.size())
    return Status::NotFound("synthetic panel: no participant '" + std::string(participant_id) +
                            "'");
  const auto q = s.model.cat->IndexOf(question_id);
  if (!q)
    return Status::NotFound("synthetic panel: no question '" + std::string(question_id) +
                            "' in the catalogue");
  if (turn < 0)
    return Status::InvalidArgument("synthetic panel: turn must be >= 0, got " +
                                   std::to_string(turn));
  synth::Rng rng(DeriveSeed(DeriveSeed(DeriveSeed(s.seed, index), Fnv1a64(question_id)),
                            static_cast<std::uint64_t>(turn)));
  synth::Participant p = s.participants[index];  // a picture shown below is this draw's only
  synth::Conversation c;
  c.day_factor = synth::DrawDayFactor(&rng);
  if (s.model.cat->question(*q).category == Category::kPicture)
    synth::ShowPicture(&rng, *s.model.lex, &p, &c);
  synth::Interview interview(s.model, &rng, s.options.yield_profile);
  SyntheticReply reply;
  reply.question_text = interview.Question(*q, &p, &c, /*after_topical=*/turn > 0);
  reply.answer = interview.Answer(*q, &p, &c);
  return reply;
}

}  // namespace screener
