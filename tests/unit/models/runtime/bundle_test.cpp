#include "models/runtime/bundle.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/hash.h"
#include "models/agent/evidence_state.h"
#include "models/runtime/screening.h"
#include "models/trainer/bundle_writer.h"
#include "tests/unit/tiny_bundle.h"

namespace screener {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// One small bundle trained once for the suite; tests copy it before damaging it.
class BundleTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto cat = testing::ShippedCatalogue();
    ASSERT_TRUE(cat.ok());
    catalogue_ = new QuestionCatalogue(std::move(cat).value());
    dir_ = new testing::TempDir();
    auto corpus = testing::SmallCohort(*catalogue_, dir_->File("cohort"), 10, 0.4);
    ASSERT_TRUE(corpus.ok());
    corpus_ = new Corpus(std::move(corpus).value());
    auto manifest = TrainBundle(*corpus_, *catalogue_, "cohort", dir_->File("bundle"), Options());
    ASSERT_TRUE(manifest.ok()) << manifest.status().ToString();
  }
  static void TearDownTestSuite() {
    delete corpus_;
    delete catalogue_;
    delete dir_;
  }
  static BundleTrainOptions Options() { return testing::TinyBundleOptions(); }
  // A copy of the bundle to damage.
  std::string Copy() {
    std::string to = scratch_.File("copy");
    fs::copy(dir_->File("bundle"), to, fs::copy_options::recursive);
    return to;
  }
  static void Write(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  }
  static nlohmann::ordered_json Manifest(const std::string& dir) {
    return nlohmann::ordered_json::parse(*ReadFile(dir + "/manifest.json"));
  }

  static QuestionCatalogue* catalogue_;
  static Corpus* corpus_;
  static testing::TempDir* dir_;
  testing::TempDir scratch_;
};
QuestionCatalogue* BundleTest::catalogue_ = nullptr;
Corpus* BundleTest::corpus_ = nullptr;
testing::TempDir* BundleTest::dir_ = nullptr;

TEST_F(BundleTest, RoundTripGivesConsistentComponents) {
  auto b = LoadBundle(dir_->File("bundle"), *catalogue_);
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  const Bundle& bundle = **b;
  EXPECT_EQ(bundle.participants.size(), 10u);
  EXPECT_EQ(bundle.encoder->dim(), bundle.scorer.dim());
  EXPECT_EQ(bundle.policy.state_dim(), 2 * catalogue_->size() + 4);  // the serving-time state
  EXPECT_EQ(bundle.policy.num_actions(), catalogue_->size());
  EXPECT_EQ(bundle.manifest["format_version"], kBundleFormatVersion);
  EXPECT_EQ(bundle.manifest["corpus"]["transcripts_sha256"], corpus_->transcripts_sha256);
  EXPECT_EQ(bundle.manifest["catalogue_sha256"], catalogue_->content_hash());
  // The typed manifest reads back what the writer wrote, and writes the same bytes.
  EXPECT_EQ(bundle.parsed_manifest.ToJson(), *ReadFile(dir_->File("bundle") + "/manifest.json"));
  EXPECT_EQ(bundle.parsed_manifest.participants.size(), bundle.participants.size());
  EXPECT_GE(bundle.FindParticipant("S001"), 0);
  EXPECT_EQ(bundle.FindParticipant("nobody"), -1);
  // Format 4: the served policy, the agent on the serving-time state, one
  // population simulator.
  EXPECT_EQ(bundle.parsed_manifest.format_version, 4);
  ASSERT_TRUE(bundle.simulator.has_value());
  EXPECT_EQ(bundle.simulator->participants(), bundle.participants.size());
  EXPECT_EQ(bundle.served_policy, bundle.parsed_manifest.policy.policy);
  EXPECT_EQ(bundle.policy.state_dim(), EvidenceState::Dim(catalogue_->size()));
  EXPECT_EQ(bundle.policy.num_actions(), catalogue_->size());
  EXPECT_EQ(bundle.agent_horizon, bundle.environment.max_turns);
  // The loaded pieces work together: a simulated session runs to its end.
  ScreeningOptions so;
  so.simulator = 0;
  auto session = ScreeningSession::Start(bundle, *catalogue_, so);
  ASSERT_TRUE(session.ok()) << session.status().ToString();
  while (!session->done()) {
    const NextQuestion n = session->Next();
    auto v = session->ResponseVector("");
    ASSERT_TRUE(v.ok());
    ASSERT_TRUE(session->Apply(n.question, *v).ok());
  }
  EXPECT_EQ(session->answered(), bundle.environment.max_turns + 1);
}

TEST_F(BundleTest, SameSeedGivesTheSameWeights) {
  auto again = TrainBundle(*corpus_, *catalogue_, "cohort", scratch_.File("again"), Options());
  ASSERT_TRUE(again.ok());
  const auto first = Manifest(dir_->File("bundle")), second = Manifest(scratch_.File("again"));
  EXPECT_EQ(second["files"], first["files"]);
  EXPECT_TRUE(first["files"].contains("answer_model.bin"));
  EXPECT_EQ(second["stop_rule"], first["stop_rule"]);
}

TEST_F(BundleTest, AnswerModelAndStopRuleRoundTrip) {
  auto b = LoadBundle(dir_->File("bundle"), *catalogue_);
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  const Bundle& bundle = **b;
  ASSERT_TRUE(bundle.answer_model.has_value());
  EXPECT_EQ(bundle.answer_model->dim(), bundle.scaler.dim());
  EXPECT_EQ(bundle.answer_model->num_questions(), catalogue_->size());
  EXPECT_EQ(bundle.answer_model->Serialize(),
            *ReadFile(dir_->File("bundle") + "/answer_model.bin"));
  // The manifest's stop rule is the loaded one, with the fit's figures.
  const auto rule = Manifest(dir_->File("bundle"))["stop_rule"];
  EXPECT_EQ(bundle.stop_rule.min_answers, rule["min_answers"].get<int>());
  EXPECT_EQ(bundle.stop_rule.confidence, rule["confidence"].get<double>());
  EXPECT_EQ(bundle.parsed_manifest.stop_rule.rule.min_answers, bundle.stop_rule.min_answers);
  // 10 participants, each held out once with AnswerModelOptions' 4 paths.
  EXPECT_EQ(rule["paths"].get<int>(), 40);
  EXPECT_GE(rule["paths"].get<int>(), rule["stopped"].get<int>());
}

TEST_F(BundleTest, RefusesFormatOneNamingBothVersions) {
  // A format-1 manifest: no stop_rule and no answer_model.bin.
  const std::string d = Copy();
  auto m = Manifest(d);
  m["format_version"] = 1;
  m.erase("stop_rule");
  m["files"].erase("answer_model.bin");
  Write(d + "/manifest.json", m.dump());
  fs::remove(d + "/answer_model.bin");
  auto b = LoadBundle(d, *catalogue_);
  EXPECT_EQ(b.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(b.status().message(), "bundle format 1 in " + d +
                                      "/manifest.json; this build reads format 4: retrain it "
                                      "(scripts/serve does)");
}

TEST_F(BundleTest, RefusesFormatTwoNamingBothVersions) {
  // A format-2 manifest: no policy section, an agent on the old state.
  const std::string d = Copy();
  auto m = Manifest(d);
  m["format_version"] = 2;
  m.erase("policy");
  Write(d + "/manifest.json", m.dump());
  auto b = LoadBundle(d, *catalogue_);
  EXPECT_EQ(b.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(b.status().message(), "bundle format 2 in " + d +
                                      "/manifest.json; this build reads format 4: retrain it "
                                      "(scripts/serve does)");
}

TEST_F(BundleTest, RefusesFormatThreeNamingBothVersions) {
  // A format-3 manifest: one simulator network per participant.
  const std::string d = Copy();
  auto m = Manifest(d);
  m["format_version"] = 3;
  m["files"].erase("simulator.bin");
  m["files"]["simulators/0000.bin"] = Sha256Hex("");
  Write(d + "/manifest.json", m.dump());
  auto b = LoadBundle(d, *catalogue_);
  EXPECT_EQ(b.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(b.status().message(), "bundle format 3 in " + d +
                                      "/manifest.json; this build reads format 4: retrain it "
                                      "(scripts/serve does)");
}

TEST_F(BundleTest, RefusesAnAnswerModelOfAnotherWidth) {
  const std::string d = Copy();
  auto loaded = LoadBundle(d, *catalogue_);
  ASSERT_TRUE(loaded.ok());
  AnswerModel::Parameters p = (*loaded)->answer_model->parameters();
  const std::size_t wider = p.dim + 1;
  p.dim = wider;
  p.question_mean.assign(p.num_questions * wider, 0.0);
  p.question_sd.assign(p.num_questions * wider, 1.0);
  p.direction.assign(wider, 0.1);
  auto model = AnswerModel::Create(p);
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  const std::string bytes = model->Serialize();
  Write(d + "/answer_model.bin", bytes);
  auto m = Manifest(d);
  m["files"]["answer_model.bin"] = Sha256Hex(bytes);
  Write(d + "/manifest.json", m.dump());
  auto b = LoadBundle(d, *catalogue_);
  EXPECT_EQ(b.status().code(), StatusCode::kCorruption);
  EXPECT_THAT(b.status().message(),
              HasSubstr("answer_model.bin: dimension is " + std::to_string(wider) +
                        ", scaler.bin's is " + std::to_string(wider - 1)));
}

TEST_F(BundleTest, RefusesAStopRuleOutOfRange) {
  const std::string d = Copy();
  auto m = Manifest(d);
  m["stop_rule"]["confidence"] = 0.3;
  Write(d + "/manifest.json", m.dump());
  auto b = LoadBundle(d, *catalogue_);
  EXPECT_EQ(b.status().code(), StatusCode::kCorruption);
  EXPECT_THAT(b.status().message(), HasSubstr("stop_rule"));
  m.erase("stop_rule");
  Write(d + "/manifest.json", m.dump());
  EXPECT_THAT(LoadBundle(d, *catalogue_).status().message(), HasSubstr("stop_rule"));
}

TEST_F(BundleTest, RefusesToReplaceAnExistingDirectoryUnlessAsked) {
  fs::create_directories(scratch_.File("taken"));
  auto r = TrainBundle(*corpus_, *catalogue_, "cohort", scratch_.File("taken"), Options());
  EXPECT_EQ(r.status().code(), StatusCode::kAlreadyExists);
}

TEST_F(BundleTest, RefusesAMismatchedCatalogue) {
  std::string text = *ReadFile(testing::SourcePath("schema/questions.json"));
  text.replace(text.find("where did you grow up?"), 22, "where were you brought up?");
  auto other = QuestionCatalogue::FromJson(text, "edited");
  ASSERT_TRUE(other.ok()) << other.status().ToString();
  auto b = LoadBundle(dir_->File("bundle"), *other);
  EXPECT_EQ(b.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_THAT(b.status().message(), HasSubstr("catalogue"));
}

TEST_F(BundleTest, RefusesAChangedFile) {
  const std::string d = Copy();
  std::string q = *ReadFile(d + "/qnet.bin");
  q[q.size() / 2] ^= 1;
  Write(d + "/qnet.bin", q);
  auto b = LoadBundle(d, *catalogue_);
  EXPECT_EQ(b.status().code(), StatusCode::kCorruption);
  EXPECT_THAT(b.status().message(), HasSubstr("qnet.bin"));
}

TEST_F(BundleTest, RefusesAMissingFile) {
  const std::string d = Copy();
  fs::remove(d + "/simulator.bin");
  auto b = LoadBundle(d, *catalogue_);
  EXPECT_EQ(b.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(b.status().message(), HasSubstr("simulator.bin"));
  EXPECT_EQ(LoadBundle(scratch_.File("none"), *catalogue_).status().code(), StatusCode::kNotFound);
}

TEST_F(BundleTest, RefusesAnotherFormatVersion) {
  const std::string d = Copy();
  auto m = Manifest(d);
  m["format_version"] = 99;
  Write(d + "/manifest.json", m.dump());
  auto b = LoadBundle(d, *catalogue_);
  EXPECT_EQ(b.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_THAT(b.status().message(), HasSubstr("format 99"));
}

TEST_F(BundleTest, RefusesAMismatchedEncoder) {
  // A different (valid) category file with its hash updated: the rebuilt
  // encoder's id no longer matches the recorded one.
  const std::string d = Copy();
  const std::string path = d + "/encoder/lexical-categories.json";
  auto cats = nlohmann::ordered_json::parse(*ReadFile(path));
  cats["categories"][0]["words"].push_back("zyzzyva");
  const std::string text = cats.dump(2);
  Write(path, text);
  auto m = Manifest(d);
  m["files"]["encoder/lexical-categories.json"] = Sha256Hex(text);
  Write(d + "/manifest.json", m.dump());
  auto b = LoadBundle(d, *catalogue_);
  EXPECT_EQ(b.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_THAT(b.status().message(), HasSubstr("encoder id"));
}

TEST_F(BundleTest, RefusesInconsistentDimensions) {
  const std::string d = Copy();
  auto m = Manifest(d);
  m["dimensions"]["response"] = 17;
  Write(d + "/manifest.json", m.dump());
  auto b = LoadBundle(d, *catalogue_);
  EXPECT_EQ(b.status().code(), StatusCode::kCorruption);
  EXPECT_THAT(b.status().message(), HasSubstr("the manifest says 17"));
}

TEST_F(BundleTest, RefusesParticipantsTheSimulatorDoesNotHave) {
  const std::string d = Copy();
  auto m = Manifest(d);
  m["participants"].erase(m["participants"].size() - 1);
  Write(d + "/manifest.json", m.dump());
  auto b = LoadBundle(d, *catalogue_);
  EXPECT_EQ(b.status().code(), StatusCode::kCorruption);
  EXPECT_THAT(b.status().message(), HasSubstr("simulator.bin participants is"));
  m = Manifest(dir_->File("bundle"));
  const bool mci = m["participants"][0]["label"] == "MCI";
  m["participants"][0]["label"] = mci ? "NL" : "MCI";
  Write(d + "/manifest.json", m.dump());
  b = LoadBundle(d, *catalogue_);
  EXPECT_EQ(b.status().code(), StatusCode::kCorruption);
  EXPECT_THAT(b.status().message(), HasSubstr("simulator.bin has label"));
}

TEST_F(BundleTest, APersonCostsOneVectorNotANetwork) {
  // Issue target: what each training participant adds stays under 10 KB.
  const std::string d = Copy();
  const auto one = LoadBundle(d, *catalogue_);
  ASSERT_TRUE(one.ok()) << one.status().ToString();
  const PopulationSimulator& sim = *(*one)->simulator;
  const std::size_t shared = 2 * sim.num_questions() * sim.dim() * sizeof(float);
  const std::size_t per_person =
      (fs::file_size(d + "/simulator.bin") - shared) / sim.participants();
  EXPECT_LT(per_person, 10u * 1024u);
  EXPECT_GE(per_person, sim.dim() * sizeof(float));
  EXPECT_FALSE(fs::exists(d + "/simulators"));
}

TEST_F(BundleTest, RefusesAnUnknownServedPolicy) {
  const std::string d = Copy();
  auto m = Manifest(d);
  m["policy"]["served"] = "oracle";
  Write(d + "/manifest.json", m.dump());
  auto b = LoadBundle(d, *catalogue_);
  EXPECT_EQ(b.status().code(), StatusCode::kCorruption);
  EXPECT_THAT(b.status().message(), HasSubstr("policy.served must be dqn, greedy or ranked"));
}

TEST_F(BundleTest, MistypedManifestFieldIsNamed) {
  const std::string d = Copy();
  auto m = Manifest(d);
  m["environment"]["max_turns"] = "many";
  Write(d + "/manifest.json", m.dump());
  auto b = LoadBundle(d, *catalogue_);
  EXPECT_EQ(b.status().code(), StatusCode::kCorruption);
  EXPECT_THAT(b.status().message(), HasSubstr("environment.max_turns"));
}

TEST_F(BundleTest, RefusesAFileNameOutsideTheBundle) {
  const std::string d = Copy();
  auto m = Manifest(d);
  m["files"]["../escape"] = "00";
  Write(d + "/manifest.json", m.dump());
  EXPECT_EQ(LoadBundle(d, *catalogue_).status().code(), StatusCode::kCorruption);
}

}  // namespace
}  // namespace screener
