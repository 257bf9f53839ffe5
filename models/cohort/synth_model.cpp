#include "models/cohort/synth_model.h"

#include <algorithm>
#include <string_view>

#include "models/cohort/synth_rng.h"

namespace screener::synth {
namespace {

// Interview plan: the questions of each block and their probabilities; an
// `after` question must have been chosen first. Documented in
// docs/synthetic-cohort.md ("Block plans").
struct PlanSpec {
  Block block;
  std::string_view id;
  double p;
  std::string_view after;
};
constexpr PlanSpec kPlan[] = {
    {kTechBlock, "tech.hear_me", 0.75, ""},
    {kTechBlock, "tech.problem_start", 0.25, ""},
    {kTechBlock, "tech.restart", 0.6, "tech.problem_start"},
    {kTechBlock, "tech.with_computer", 0.35, ""},
    {kTechBlock, "tech.used_computer", 0.3, ""},
    {kTechBlock, "tech.internet_use", 0.25, ""},
    {kTechBlock, "tech.opinion_new_tech", 0.3, ""},
    {kTechBlock, "tech.setup_help", 0.15, ""},
    {kActivityBlock, "activity_check.yesterday", 0.85, ""},
    {kActivityBlock, "activity_check.anything_else", 0.55, ""},
    {kActivityBlock, "activity_check.go_outside", 0.5, ""},
    {kActivityBlock, "activity_check.how_long_out", 0.55, ""},
    {kActivityBlock, "activity_check.like_activity", 0.35, ""},
    {kActivityBlock, "activity_check.like_it", 0.25, ""},
    {kActivityBlock, "activity_check.how_often", 0.3, ""},
    {kActivityBlock, "activity_check.who_with", 0.3, ""},
    {kActivityBlock, "activity_check.morning_routine", 0.25, ""},
    {kActivityBlock, "activity_check.plans_tomorrow", 0.25, ""},
    // picture: what_see first, the rest shuffled
    {kPictureBlock, "picture.what_see", 1.0, ""},
    {kPictureBlock, "picture.when_taken", 0.7, ""},
    {kPictureBlock, "picture.where_taken", 0.6, ""},
    {kPictureBlock, "picture.who_people", 0.45, ""},
    {kPictureBlock, "picture.how_many_fit", 0.5, ""},
    {kPictureBlock, "picture.object_used", 0.45, ""},
    {kPictureBlock, "picture.happened_before", 0.3, ""},
    {kPictureBlock, "picture.time_period", 0.55, ""},
    {kPictureBlock, "picture.feeling", 0.3, ""},
    {kPictureBlock, "picture.remind", 0.4, ""},
    {kOccupationBlock, "occupation.what_work", 0.8, ""},
    {kOccupationBlock, "occupation.start_working", 0.75, ""},
    {kOccupationBlock, "occupation.occupation_like", 0.5, ""},
    {kOccupationBlock, "occupation.how_long_job", 0.5, ""},
    {kOccupationBlock, "occupation.enjoy_most_job", 0.4, ""},
    {kOccupationBlock, "occupation.get_into", 0.35, ""},
    {kOccupationBlock, "occupation.retire", 0.5, ""},
    {kOccupationBlock, "occupation.enjoy_school", 0.3, ""},
    {kHobbiesBlock, "hobbies.any_hobbies", 0.7, ""},
    {kHobbiesBlock, "hobbies.type_hobby", 0.6, ""},
    {kHobbiesBlock, "hobbies.how_long_hobby", 0.45, ""},
    {kHobbiesBlock, "hobbies.learn_hobby", 0.35, ""},
    {kHobbiesBlock, "hobbies.free_time", 0.35, ""},
    {kHobbiesBlock, "hobbies.something_new", 0.2, ""},
    {kFamilyBlock, "family.children", 0.7, ""},
    {kFamilyBlock, "family.when_meet_so", 0.6, ""},
    {kFamilyBlock, "family.where_meet_so", 0.5, ""},
    {kFamilyBlock, "family.family_nearby", 0.35, ""},
    {kFamilyBlock, "family.talk_family_member", 0.45, ""},
    {kFamilyBlock, "family.family_member_news", 0.4, ""},
    {kFamilyBlock, "family.siblings", 0.35, ""},
    {kTravelBlock, "travel.favorite_trip", 0.6, ""},
    {kTravelBlock, "travel.been_to_place", 0.55, ""},
    {kTravelBlock, "travel.how_get_there", 0.35, ""},
    {kTravelBlock, "travel.who_went_with", 0.4, ""},
    {kTravelBlock, "travel.abroad", 0.3, ""},
    {kTravelBlock, "travel.travel_plans", 0.35, ""},
    {kEntertainmentBlock, "entertainment.seen_shows", 0.75, ""},
    {kEntertainmentBlock, "entertainment.show_about", 0.55, ""},
    {kEntertainmentBlock, "entertainment.watch_show", 0.35, ""},
    {kEntertainmentBlock, "entertainment.think_of_show", 0.35, ""},
    {kEntertainmentBlock, "entertainment.favorite_movie", 0.3, ""},
    {kEntertainmentBlock, "entertainment.read_books", 0.35, ""},
    {kEntertainmentBlock, "entertainment.music", 0.3, ""},
    {kSocialBlock, "social.anyone_visit", 0.55, ""},
    {kSocialBlock, "social.familiar_faces", 0.45, ""},
    {kSocialBlock, "social.dinner_where", 0.45, ""},
    {kSocialBlock, "social.opinion_social_topic", 0.55, ""},
    {kSocialBlock, "social.see_friends", 0.35, ""},
    {kSocialBlock, "social.phone_calls", 0.35, ""},
    {kSocialBlock, "social.clubs", 0.3, ""},
    {kSocialBlock, "social.gatherings", 0.3, ""},
    {kLivingBlock, "living_situation.who_lives_with", 0.6, ""},
    {kLivingBlock, "living_situation.how_long_lived", 0.45, ""},
    {kLivingBlock, "living_situation.grew_up", 0.55, ""},
    {kLivingBlock, "living_situation.neighborhood", 0.4, ""},
    {kLivingBlock, "living_situation.like_home", 0.3, ""},
    {kPetsBlock, "pets.have_pets", 1.0, ""},
    {kPetsBlock, "pets.pet_name", 0.6, ""},
    {kPetsBlock, "pets.how_long_pet", 0.5, ""},
};
constexpr Category kBlockCategory[kBlockCount] = {
    Category::kTech,    Category::kActivityCheck,   Category::kPicture, Category::kOccupation,
    Category::kHobbies, Category::kFamily,          Category::kTravel,  Category::kEntertainment,
    Category::kSocial,  Category::kLivingSituation, Category::kPets};
constexpr std::string_view kBlockTopic[kBlockCount] = {
    "tech",   "activity",      "picture", "occupational", "hobby", "family",
    "travel", "entertainment", "social",  "living",       "pet"};
// Greetings that open a conversation, with their weights.
constexpr std::pair<std::string_view, double> kFirstGreetings[] = {
    {"greetings.how_are_you", 0.5},
    {"greetings.nice_to_see_you", 0.2},
    {"greetings.how_was_weekend", 0.1},
    {"greetings.anything_new", 0.1},
    {"greetings.weather", 0.1}};

using KeyIndex = std::unordered_map<std::string_view, std::size_t>;

Status CompileList(const std::vector<std::string>& src, std::vector<Template>* out) {
  for (std::string_view s : src) {
    Template t;
    std::string err;
    if (!CompileTemplate(s, &LookupFact, &t, &err))
      return Status::Internal("synthetic cohort: " + err);
    out->push_back(std::move(t));
  }
  return Status::Ok();
}

// Catalogue index of `id`, or of the entry with the same tail in another
// category; kNone when absent.
std::size_t FindQuestion(const QuestionCatalogue& cat, std::string_view id) {
  if (auto i = cat.IndexOf(id)) return *i;
  const std::size_t dot = id.find('.');
  if (dot == std::string_view::npos) return kNone;
  const std::string_view tail = id.substr(dot);
  for (std::size_t q = 0; q < cat.size(); ++q)
    if (std::string_view(cat.question(q).id).ends_with(tail)) return q;
  return kNone;
}

// The intents' own fields: templates, category, role in the flow.
Status CompileIntents(Model* model, KeyIndex* by_key) {
  const auto& sources = model->lex->intents;
  model->intents.resize(sources.size());
  for (std::size_t i = 0; i < sources.size(); ++i) {
    Intent& in = model->intents[i];
    in.src = &sources[i];
    in.weight = sources[i].weight;
    SCREENER_RETURN_IF_ERROR(CompileList(sources[i].main, &in.main));
    SCREENER_RETURN_IF_ERROR(CompileList(sources[i].more, &in.own_more));
    (*by_key)[sources[i].key] = i;
    std::string_view k = in.src->key;
    if (k.starts_with("category:")) k.remove_prefix(9);
    const std::string_view head = k.substr(0, k.find('.'));
    const auto category = ParseCategory(head);
    in.topic = category ? static_cast<int>(*category) : static_cast<int>(Category::kUnspecified);
    in.follows_previous =
        head == "confirmation" || head == "clarification" || head == "unspecified";
    in.sets_topic = !in.follows_previous && head != "greetings" && head != "goodbye";
  }
  return Status::Ok();
}

// Elaboration pools: own `more` clauses, then those of the `like` intent.
Status LinkElaborations(const KeyIndex& by_key, Model* model) {
  for (auto& in : model->intents) {
    for (const auto& t : in.own_more) in.more.push_back(&t);
    if (in.src->like.empty()) continue;
    auto it = by_key.find(in.src->like);
    if (it == by_key.end())
      return Status::Internal("synthetic cohort: unknown intent '" + in.src->like + "'");
    for (const auto& t : model->intents[it->second].own_more) in.more.push_back(&t);
  }
  return Status::Ok();
}

Status CompileClauses(Model* model) {
  const ClausePools& c = model->lex->clauses;
  SCREENER_RETURN_IF_ERROR(CompileList(c.drift, &model->drift));
  SCREENER_RETURN_IF_ERROR(CompileList(c.forget, &model->forget));
  SCREENER_RETURN_IF_ERROR(CompileList(c.empty_picture, &model->empty_units));
  SCREENER_RETURN_IF_ERROR(CompileList(c.short_tags, &model->tags));
  return CompileList(c.forget_tags, &model->forget_tags);
}

// Question -> intent: exact id, else the same id tail in another category
// ("activity_check.start_working" ~ "occupation.start_working"), else the
// category fallback.
void MapQuestions(const KeyIndex& by_key, Model* model) {
  const auto& sources = model->lex->intents;
  const QuestionCatalogue& cat = *model->cat;
  KeyIndex by_tail;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const std::string_view k = sources[i].key;
    if (k.starts_with("category:") || k.find('.') == std::string_view::npos) continue;
    by_tail.emplace(k.substr(k.find('.') + 1), i);
  }
  model->intent_of_question.resize(cat.size());
  for (std::size_t q = 0; q < cat.size(); ++q) {
    const Question& question = cat.question(q);
    auto it = by_key.find(question.id);
    const std::size_t dot = question.id.find('.');
    if (it == by_key.end() && dot != std::string::npos) {
      auto t = by_tail.find(std::string_view(question.id).substr(dot + 1));
      if (t != by_tail.end()) it = by_key.find(sources[t->second].key);
    }
    if (it == by_key.end()) {
      std::string key = "category:" + std::string(CategoryName(question.category));
      it = by_key.find(key);
      if (it == by_key.end()) it = by_key.find("category:unspecified");
    }
    model->intent_of_question[q] = it->second;
  }
}

// Known questions with their probabilities; unknown catalogue questions of a
// block's category join it with p = 0.3.
void PlanBlocks(Model* model) {
  const QuestionCatalogue& cat = *model->cat;
  std::vector<bool> planned(cat.size(), false);
  for (int b = 0; b < kBlockCount; ++b) {
    auto& items = model->blocks[b];
    for (const PlanSpec& s : kPlan) {
      const std::size_t q = s.block == b ? FindQuestion(cat, s.id) : kNone;
      if (q == kNone) continue;
      PlanItem item{q, s.p, -1};
      if (!s.after.empty()) {
        const std::size_t rq = FindQuestion(cat, s.after);
        for (std::size_t k = 0; k < items.size(); ++k)
          if (items[k].question == rq) item.needs_item = static_cast<int>(k);
        if (item.needs_item < 0) continue;
      }
      items.push_back(item);
      planned[q] = true;
    }
  }
  for (int b = 0; b < kBlockCount; ++b)
    for (std::size_t q : cat.IndicesOf(kBlockCategory[b]))
      if (!planned[q]) {
        model->blocks[b].push_back({q, 0.3, -1});
        planned[q] = true;
      }
}

// Greetings (the first turn is always a greetings entry), goodbye and the
// follow-up entries.
Status FindFrame(Model* model) {
  const QuestionCatalogue& cat = *model->cat;
  for (const auto& [id, w] : kFirstGreetings)
    if (FindQuestion(cat, id) != kNone) model->greetings.push_back({FindQuestion(cat, id), w});
  const auto all_greetings = cat.IndicesOf(Category::kGreetings);
  if (model->greetings.empty())
    for (std::size_t q : all_greetings) model->greetings.push_back({q, 1.0});
  if (model->greetings.empty())
    return Status::InvalidArgument("synthetic cohort: the catalogue has no greetings entry");
  model->second_greetings = all_greetings;
  model->goodbye = cat.goodbye_index();
  model->confirmations = cat.IndicesOf(Category::kConfirmation);
  model->clarifications = cat.IndicesOf(Category::kClarification);
  model->general = FindQuestion(cat, "unspecified.general");
  if (model->general == kNone) {
    auto g = cat.UnspecifiedFor("general");
    if (g) model->general = *g;
  }
  for (int b = 0; b < kBlockCount; ++b) {
    auto u = cat.UnspecifiedFor(kBlockTopic[b]);
    model->follow_up[b] = u ? *u : model->general;
  }
  if (auto u = cat.UnspecifiedFor("scheduling")) model->scheduling = *u;
  if (auto u = cat.UnspecifiedFor("health")) model->health = *u;
  return Status::Ok();
}

NamedQuestions FindNamed(const QuestionCatalogue& cat) {
  NamedQuestions q;
  q.went_to_place = FindQuestion(cat, "confirmation.went_to_place");
  q.still_do = FindQuestion(cat, "confirmation.still_do");
  q.had_good_time = FindQuestion(cat, "confirmation.had_good_time");
  q.is_that_right = FindQuestion(cat, "confirmation.is_that_right");
  q.say_again = FindQuestion(cat, "clarification.say_again");
  q.elaborate = FindQuestion(cat, "clarification.elaborate");
  q.what_makes = FindQuestion(cat, "clarification.what_makes_you_say");
  q.why_do = FindQuestion(cat, "clarification.why_do_that");
  q.what_mean = FindQuestion(cat, "clarification.what_mean");
  q.pet_name = FindQuestion(cat, "pets.pet_name");
  q.how_long_pet = FindQuestion(cat, "pets.how_long_pet");
  q.how_many_fit = FindQuestion(cat, "picture.how_many_fit");
  return q;
}

// The intents whose weights the alt profile permutes: question intents (not
// category fallbacks) other than greetings and goodbye, which every
// conversation asks whatever the policy.
std::vector<std::size_t> PermutedIntents(const std::vector<Intent>& intents) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < intents.size(); ++i) {
    const Intent& in = intents[i];
    const bool frame = in.topic == static_cast<int>(Category::kGreetings) ||
                       in.topic == static_cast<int>(Category::kGoodbye);
    if (!in.src->key.starts_with("category:") && !frame) out.push_back(i);
  }
  return out;
}

// The nearest position j to i whose exchange of sources with i leaves both
// taking a weight from another category; i itself when there is none.
std::size_t RepairPartner(const std::vector<int>& topic, const std::vector<std::size_t>& source,
                          std::size_t i) {
  const std::size_t n = topic.size();
  auto ok = [&](std::size_t at, std::size_t from) { return topic[at] != topic[from]; };
  for (std::size_t d = 1; d < n; ++d)
    for (std::size_t j : {i + d, i - d})  // i - d wraps to a huge value when d > i
      if (j < n && ok(i, source[j]) && ok(j, source[i])) return j;
  return i;
}

}  // namespace

std::vector<double> AltWeights(const std::vector<Intent>& intents) {
  std::vector<double> out;
  out.reserve(intents.size());
  for (const Intent& in : intents) out.push_back(in.src->weight);
  // Rank by default weight, highest first; ties in a seeded order.
  std::vector<std::size_t> rank = PermutedIntents(intents);
  Rng rng(kAltYieldSeed);
  rng.Shuffle(&rank);
  std::stable_sort(rank.begin(), rank.end(), [&](std::size_t a, std::size_t b) {
    return intents[a].src->weight > intents[b].src->weight;
  });
  // Rank r takes the weight of rank n-1-r, then same-category takes are repaired.
  const std::size_t n = rank.size();
  std::vector<int> topic(n);
  std::vector<std::size_t> source(n);
  for (std::size_t r = 0; r < n; ++r) {
    topic[r] = intents[rank[r]].topic;
    source[r] = n - 1 - r;
  }
  for (std::size_t r = 0; r < n; ++r)
    if (topic[r] == topic[source[r]]) std::swap(source[r], source[RepairPartner(topic, source, r)]);
  for (std::size_t r = 0; r < n; ++r) out[rank[r]] = intents[rank[source[r]]].src->weight;
  return out;
}

Result<Model> BuildModel(const QuestionCatalogue& cat) {
  Model model;
  model.cat = &cat;
  SCREENER_ASSIGN_OR_RETURN(model.lex, EmbeddedLexicon());
  KeyIndex by_key;
  SCREENER_RETURN_IF_ERROR(CompileIntents(&model, &by_key));
  SCREENER_RETURN_IF_ERROR(LinkElaborations(by_key, &model));
  SCREENER_RETURN_IF_ERROR(CompileClauses(&model));
  MapQuestions(by_key, &model);
  for (const auto& st : cat.slot_types()) model.slot_values[st.name] = &st.values;
  PlanBlocks(&model);
  SCREENER_RETURN_IF_ERROR(FindFrame(&model));
  model.q = FindNamed(cat);
  const std::vector<double> alt = AltWeights(model.intents);
  for (std::size_t i = 0; i < alt.size(); ++i) model.intents[i].alt_weight = alt[i];
  return model;
}

}  // namespace screener::synth
