#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "models/cohort/synthetic_cohort.h"
#include "models/tools/lab_flags.h"

namespace screener {
namespace {

struct SynthArgs {
  std::string out, catalogue;
  std::string yield_profile = "default";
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

int RunSynth(SynthArgs a) {
  const auto profile = ParseYieldProfile(a.yield_profile);
  if (!profile)
    return Fail(Status::InvalidArgument("--yield-profile: expected default or alt, got '" +
                                        a.yield_profile + "'"));
  a.options.yield_profile = *profile;
  auto cat = LoadCatalogue(a.catalogue);
  if (!cat.ok()) return Fail(cat.status());
  const auto t0 = std::chrono::steady_clock::now();
  auto summary = WriteSyntheticCohort(*cat, a.options, a.out);
  if (!summary.ok()) return Fail(summary.status());
  if (a.json) {
    auto j = SummaryJson(*summary);
    j["seed"] = a.options.seed;
    j["yield_profile"] = YieldProfileName(summary->yield_profile);
    j["seconds"] = SecondsSince(t0);
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  const SynthSummary& s = *summary;
  std::printf(
      "wrote synthetic cohort (seed %llu, generator v%d, yield profile %s) to %s in %.2f s\n",
      static_cast<unsigned long long>(a.options.seed), kSyntheticCohortVersion,
      std::string(YieldProfileName(s.yield_profile)).c_str(), a.out.c_str(), SecondsSince(t0));
  std::printf("  participants %d (MCI %d, NL %d), conversations %d, question turns %lld\n",
              s.participants, s.mci, s.nl, s.conversations,
              static_cast<long long>(s.question_turns));
  return kExitOk;
}

}  // namespace

LabCommand AddSynthCommand(CLI::App* app, const std::string* catalogue) {
  auto sa = std::make_shared<SynthArgs>();
  auto* syn = app->add_subcommand("synth", "generate the synthetic cohort");
  syn->add_option("--out", sa->out, "corpus directory to write")->required();
  syn->add_option("--seed", sa->options.seed, "seed of all randomness");
  syn->add_option("--participants", sa->options.participants, "number of participants")
      ->check(CLI::PositiveNumber);
  syn->add_option("--mci-fraction", sa->options.mci_fraction, "fraction of participants with MCI")
      ->check(CLI::Range(0.0, 1.0));
  syn->add_flag("--with-question-ids", sa->options.with_question_ids,
                "write the true question_id on interviewer lines");
  syn->add_option("--yield-profile", sa->yield_profile,
                  "which questions carry the MCI signal: default, or alt (the weights permuted "
                  "across categories; docs/synthetic-cohort.md)")
      ->check(CLI::IsMember({"default", "alt"}));
  syn->add_flag("--json", sa->json, "print the summary as JSON");
  return {syn, [sa, catalogue] {
            sa->catalogue = *catalogue;
            return RunSynth(*sa);
          }};
}

}  // namespace screener
