// Tests for the CHAT reader (common/src/chat.cpp). The ChatCleanChecklist
// table is the 44-item checklist of /work/shared/docs/chat-format.md (items 36
// and 44 need a whole file and are in ChatParseChecklist).
#include "common/chat.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "tests/unit/test_paths.h"

namespace screener {
namespace {

// ---------------------------------------------------------------------------
// Cleaning: the checklist
// ---------------------------------------------------------------------------

struct CleanCase {
  const char* name;        // test name suffix
  std::string_view input;  // content of a "*PAR:\t" line
  const char* clean;       // expected in clean mode (default options)
  const char* verbatim;    // expected in verbatim mode; nullptr = same as clean
  bool excluded = false;   // expected [+ exc] flag (both modes)
};

void PrintTo(const CleanCase& c, std::ostream* os) { *os << c.name; }

std::string CaseName(const ::testing::TestParamInfo<CleanCase>& info) { return info.param.name; }

class ChatCleanChecklist : public ::testing::TestWithParam<CleanCase> {};

TEST_P(ChatCleanChecklist, CleanMode) {
  const CleanCase& c = GetParam();
  const ChatCleanResult r = CleanChatUtterance(c.input);
  EXPECT_EQ(r.text, c.clean) << "input: " << c.input;
  EXPECT_EQ(r.excluded, c.excluded);
}

TEST_P(ChatCleanChecklist, VerbatimMode) {
  const CleanCase& c = GetParam();
  ChatCleanOptions options;
  options.verbatim = true;
  const ChatCleanResult r = CleanChatUtterance(c.input, options);
  EXPECT_EQ(r.text, c.verbatim ? c.verbatim : c.clean) << "input: " << c.input;
  EXPECT_EQ(r.excluded, c.excluded);
}

const CleanCase kChecklist[] = {
    {"Item01_DashFillers", "&-uh the boy is &-um taking cookies .",
     "uh the boy is um taking cookies", nullptr},
    {"Item02_LegacyFillerAndEvent", "&uh I think the jar is gonna fall &=laughs .",
     "uh I think the jar is gonna fall", nullptr},
    {"Item03_Fragment", "the boy &+fa falls .", "the boy falls", nullptr},
    {"Item04_Nonword", "&~gaga want it .", "want it", nullptr},
    {"Item05_OmittedWord", "I 0am done .", "I done", nullptr},
    {"Item06_Untranscribed", "xxx the stool yyy .", "the stool", nullptr},
    {"Item07_WwwOnly", "www .", "", nullptr},
    {"Item08_BareZeroWithParalinguistic", "0 [=! laughs] .", "", nullptr},
    {"Item09_Repetition", "the [/] the boy .", "the boy", "the the boy"},
    {"Item10_Retracing", "<the boy> [//] the girl is .", "the girl is", "the boy the girl is"},
    {"Item11_Reformulation", "<all of my friends had> [///] we all decided .", "we all decided",
     "all of my friends had we all decided"},
    {"Item12_FalseStart", "<I wanted> [/-] &-uh when is Margie coming ?",
     "uh when is Margie coming", "I wanted uh when is Margie coming"},
    {"Item13_UnclearRetrace", "it [/?] it goes .", "it goes", "it it goes"},
    {"Item14_Replacement", "he goed [: went] home .", "he went home", "he goed home"},
    {"Item15_RealWordReplacement", "a piece [:: peach] .", "a peach", "a piece"},
    {"Item16_ChainedCodes", "tika@u [: kitty] [* p:n] [//] kitty is nice .", "kitty is nice",
     "tika kitty is nice"},
    {"Item17_ErrorThenRetrace", "the dog [* p:w] [/] dog .", "the dog", "the dog dog"},
    {"Item18_BareErrorCode", "he goed [*] to school .", "he goed to school", nullptr},
    {"Item19_Explanation", "that one [= the red ball] .", "that one", nullptr},
    {"Item20_Uncertain", "I want the birfer [?] .", "I want the birfer", nullptr},
    {"Item21_Stress", "no [!] I said no [!!] !", "no I said no", nullptr},
    {"Item22a_Overlap", "do you want <a cookie> [>] ?", "do you want a cookie", nullptr},
    {"Item22b_IndexedOverlap", "<cookie> [<2] !", "cookie", nullptr},
    {"Item23_Pauses", "I (.) want (..) a (...) cookie (1.5) now (1:05.3) .", "I want a cookie now",
     nullptr},
    {"Item24_OverlapPoints", "⌈yeah⌉ ⌊2 no⌋2 butt⌈er⌉ .", "yeah no butter", nullptr},
    {"Item25a_Satellite", "Mommy ‡ I want some .", "Mommy I want some", nullptr},
    {"Item25b_EndSatellite", "that's right „ isn't it ?", "that's right isn't it", nullptr},
    {"Item26_PitchAndContour", "he↑llo ↓no → okay .", "hello no okay", nullptr},
    {"Item27_Compounds", "ice+cream out_of here .", "ice cream out of here", nullptr},
    {"Item28_AtSuffixes", "b@l is bonjour@s:fra and gumma@c .", "b is bonjour and gumma", nullptr},
    {"Item29_InWordMarks", "(be)cause dryin(g) no:: ja^ja .", "because drying no jaja", nullptr},
    {"Item30_ExcPostcode", "oh yes . [+ exc]", "oh yes", nullptr, true},
    {"Item31_GramPostcodeAndBullet",
     "water on the floor . [+ gram] \x15"
     "512280_513039\x15",
     "water on the floor", nullptr},
    {"Item32_LinkerAndInterruption", "+< but I +/.", "but I", nullptr},
    {"Item33a_QuotationTerminator", "so he said +\"/.", "so he said", nullptr},
    {"Item33b_QuotationLinker", "+\" I wanna come .", "I wanna come", nullptr},
    {"Item34_MultiwordFillerAndOtherSpeaker", "&-you_know it was &*INV:mhm big .",
     "you know it was big", nullptr},
    {"Item35_FpFiller", "um@fp yes .", "um yes", nullptr},
    // Item 36 is the joined form of a main line and its continuation line; the
    // joining itself is tested in ChatParseChecklist.Item36_ContinuationLine.
    {"Item36_JoinedContinuation",
     "&-uh <the boy> [//] the boy is getting cookies out of the (.) jar . \x15"
     "2500_7100\x15",
     "uh the boy is getting cookies out of the jar",
     "uh the boy the boy is getting cookies out of the jar"},
    {"Item37_NestedRetraceInGroup", "(..) &wh <what else am I [/] &sup I_mean what> [//] what +..?",
     "what", "what else am I I mean what what"},
    {"Item38_QuoteMarks", "“ he said ” ‹ blue › .", "he said blue", nullptr},
    {"Item39_LanguagePrecode", "[- spa] hola amigo .", "hola amigo", nullptr},
    {"Item40_CommentCodes", "hi [% whispered] there [%act: points] [^ note] .", "hi there",
     nullptr},
    {"Item41_Repeat", "word [x 3] .", "word", "word word word"},
    {"Item42_LongEvent", "tell me &{l=laughs what &}l=laughs you see .", "tell me what you see",
     nullptr},
    {"Item43_GluedTerminator", "I am done.", "I am done", nullptr},
};

INSTANTIATE_TEST_SUITE_P(, ChatCleanChecklist, ::testing::ValuesIn(kChecklist), CaseName);

TEST(ChatCleanChecklistOptions, Item06_UnknownAsUnk) {
  ChatCleanOptions options;
  options.keep_unknown_as_unk = true;
  EXPECT_EQ(CleanChatUtterance("xxx the stool yyy .", options).text, "<unk> the stool <unk>");
  EXPECT_EQ(CleanChatUtterance("www .", options).text, "<unk>");
  EXPECT_EQ(CleanChatUtterance("xx and yy .", options).text, "<unk> and <unk>");
}

TEST(ChatCleanChecklistOptions, Item30_ExcOnlyForExc) {
  EXPECT_FALSE(CleanChatUtterance("oh yes . [+ gram]").excluded);
  EXPECT_FALSE(CleanChatUtterance("oh yes . [+ excl]").excluded);
  EXPECT_TRUE(CleanChatUtterance("oh yes . [+exc]").excluded);
  EXPECT_TRUE(CleanChatUtterance("[+ exc] oh yes .").excluded);  // wherever it appears
}

// ---------------------------------------------------------------------------
// Cleaning: further cases (product choices documented in docs/chat-import.md)
// ---------------------------------------------------------------------------

class ChatCleanExtra : public ::testing::TestWithParam<CleanCase> {};

TEST_P(ChatCleanExtra, CleanMode) {
  const CleanCase& c = GetParam();
  const ChatCleanResult r = CleanChatUtterance(c.input);
  EXPECT_EQ(r.text, c.clean) << "input: " << c.input;
  EXPECT_EQ(r.excluded, c.excluded);
}

TEST_P(ChatCleanExtra, VerbatimMode) {
  const CleanCase& c = GetParam();
  ChatCleanOptions options;
  options.verbatim = true;
  const ChatCleanResult r = CleanChatUtterance(c.input, options);
  EXPECT_EQ(r.text, c.verbatim ? c.verbatim : c.clean) << "input: " << c.input;
}

const CleanCase kExtra[] = {
    {"Empty", "", "", nullptr},
    {"WhitespaceOnly", " \t  ", "", nullptr},
    {"TerminatorOnly", "?", "", nullptr},
    {"RunsOfWhitespace", "  a \t  b   c  .  ", "a b c", nullptr},
    {"NestedGroups", "<<the dog> [?]> [/] the cat .", "the cat", "the dog the cat"},
    {"RetraceInsideNestedGroup", "<a <b c> [/] d> [//] e .", "e", "a b c d e"},
    {"GroupWithoutSpaceBeforeClose", "<Humpty_Dumpty > [/] Humpty_Dumpty . [+ IMIT]",
     "Humpty Dumpty", "Humpty Dumpty Humpty Dumpty"},
    {"GroupReplacement", "<a b> [: x y] z .", "x y z", "a b z"},
    {"ReplacementWithMarkupInTarget", "gonna [: going_to] go .", "going to go", "gonna go"},
    {"RetraceOfReplacement", "de [: the] [/] the paper .", "the paper", "de the paper"},
    {"ExcludedMaterial", "the dog [e] barks .", "the barks", "the dog barks"},
    {"RepeatGroupVerbatim", "<bye bye> [x 2] .", "bye bye", "bye bye bye bye"},
    {"RepeatNoSpace", "no [x3] .", "no", "no no no"},
    {"UntranscribedUnderRetrace", "xxx [/] the dog .", "the dog", nullptr},
    {"UntranscribedWithMarks", "⌈xxx⌉ yes xxx: .", "yes", nullptr},
    {"RetraceAfterDroppedFragment", "the &+b [/] boy .", "the boy", nullptr},
    {"CodeRightAfterGroupOpen", "a <[/] b> c .", "a b c", nullptr},
    {"StrayCloseAngle", "a > b .", "a b", nullptr},
    {"UnclosedGroup", "<a b .", "a b", nullptr},
    {"UnterminatedBracket", "hello [* p:w there .", "hello", nullptr},
    {"BracketGluedToWord", "dog[/] dog .", "dog", "dog dog"},
    {"PauseIsTransparentToScope", "the (.) [/] the boy .", "the boy", "the the boy"},
    {"PauseGluedToWord", "hello(.) there .", "hello there", nullptr},
    {"BareMediaTime", "hello 123_456 there .", "hello there", nullptr},
    {"OldSoundBullet", "hi . \x15%snd:\"f\"_1_2\x15", "hi", nullptr},
    {"UnclosedBullet",
     "hi \x15"
     "123_4",
     "hi", nullptr},
    {"LegacyFragmentsDropped", "&a &steps &wh the boy .", "the boy", nullptr},
    {"LegacyFillerWhitelist", "&er &ah &eh &hm &hmm &mm &Um .", "er ah eh hm hmm mm Um", nullptr},
    {"LengthenedFiller", "&-um: okay .", "um okay", nullptr},
    {"FillerWithSuffix", "&-uh@fp ok .", "uh ok", nullptr},
    {"LengtheningInsideWord", "m:hm hm: .", "mhm hm", nullptr},
    {"ShorteningWholeWord", "xxx (th)at ?", "that", nullptr},
    {"ApostrophesAndHyphens", "don't self-conscious Eve's .", "don't self-conscious Eve's",
     nullptr},
    {"PosTag", "word$n ok .", "word ok", nullptr},
    {"CaDelimiters", "°soft° ∆fast∆ ∇slow∇ .", "soft fast slow", nullptr},
    {"Underline", "\x02\x01word\x02\x02 here .", "word here", nullptr},
    {"StressMarks", "ˈhello baˌnana .", "hello banana", nullptr},
    {"OverlapGluedWithIndex", "Yeah⌋⌈2 hey .", "Yeah hey", nullptr},
    {"AllTerminators",
     "a +... b +..? c +!? d +/. e +/? f +//. g +//? h +\"/. i +\". j +. k ≈ l ≋ m +≈ n +≋ o ⇗ p ↗ "
     "q → r ↘ s ⇘ t ! u ? v .",
     "a b c d e f g h i j k l m n o p q r s t u v", nullptr},
    {"AllLinkers", "+< +^ ++ +\" +, yes .", "yes", nullptr},
    {"AllSeparators", "a , b ; c : d ‡ e „ f ∞ g ≡ h .", "a b c d e f g h", nullptr},
    {"GluedSeparators", "yes, no; maybe .", "yes no maybe", nullptr},
    {"GluedTerminators", "really? yes! no+... .", "really yes no", nullptr},
    {"AllWordlessCodes",
     "a [*] b [* m:+ed] c [= x] d [=! y] e [=? z] f [% w] g [%act: v] h [^ u] i [^c] j [!] k [!!] "
     "l [?] m [<] n [>] o [<1] p [>1] q [- eng] r [+ gram] .",
     "a b c d e f g h i j k l m n o p q r", nullptr},
    {"OtherSpeakerInsideGroup", "<I &*INV:yeah think> [/] I think .", "I think", "I think I think"},
    {"ZeroInsideGroup", "<0is he> [//] he is .", "he is", "he he is"},
    {"NonBreakingSpaceSplits", "a\u00a0b .", "a b", nullptr},
    {"CurlyApostropheKept", "don’t .", "don’t", nullptr},
    {"NonLatinScript", "你好 привет .", "你好 привет", nullptr},
};

INSTANTIATE_TEST_SUITE_P(, ChatCleanExtra, ::testing::ValuesIn(kExtra), CaseName);

TEST(ChatCleanExtraOptions, UnkUnderRetraceIsDropped) {
  ChatCleanOptions options;
  options.keep_unknown_as_unk = true;
  EXPECT_EQ(CleanChatUtterance("<xxx the> [//] yyy the dog .", options).text, "<unk> the dog");
  options.verbatim = true;
  EXPECT_EQ(CleanChatUtterance("<xxx the> [//] yyy the dog .", options).text,
            "<unk> the <unk> the dog");
}

TEST(ChatCleanExtraOptions, RepeatIsCapped) {
  ChatCleanOptions options;
  options.verbatim = true;
  const std::string text = CleanChatUtterance("go [x 100000] .", options).text;
  EXPECT_EQ(std::count(text.begin(), text.end(), ' ') + 1, 100);
}

TEST(ChatCleanExtraOptions, DeepNestingDoesNotCrash) {
  std::string s;
  for (int i = 0; i < 100; ++i) s += "<a ";
  for (int i = 0; i < 100; ++i) s += "b> [/] ";
  s += "c .";
  EXPECT_EQ(CleanChatUtterance(s).text, "c");
}

TEST(ChatCleanExtraOptions, InvalidUtf8IsPassedThroughWithoutCrash) {
  // CleanChatUtterance does not validate (ParseChat does); bytes are copied.
  EXPECT_EQ(CleanChatUtterance("a\xff b .").text, "a\xff b");
}

TEST(ChatCleanExtraOptions, OutputHasNoStraySpaces) {
  for (const CleanCase& c : kChecklist) {
    for (bool verbatim : {false, true}) {
      ChatCleanOptions options;
      options.verbatim = verbatim;
      const std::string t = CleanChatUtterance(c.input, options).text;
      if (t.empty()) continue;
      EXPECT_NE(t.front(), ' ') << c.name;
      EXPECT_NE(t.back(), ' ') << c.name;
      EXPECT_EQ(t.find("  "), std::string::npos) << c.name;
    }
  }
}

// ---------------------------------------------------------------------------
// Parsing
// ---------------------------------------------------------------------------

// A small valid file around `body` (lines after @ID).
std::string File(std::string_view body) {
  std::string s =
      "@UTF8\n"
      "@Begin\n"
      "@Languages:\teng\n"
      "@Participants:\tPAR Participant, INV Sue Investigator\n"
      "@ID:\teng|Pitt|PAR|57;|male|ProbableAD||Participant|18||\n"
      "@ID:\teng|Pitt|INV|||||Investigator|||\n";
  s.append(body);
  s.append("@End\n");
  return s;
}
constexpr std::size_t kFirstBodyLine = 7;

ChatTranscript ParseOk(std::string_view contents, const ChatCleanOptions& options = {}) {
  Result<ChatTranscript> r = ParseChat(contents, "t.cha", options);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return r.ok() ? std::move(r).value() : ChatTranscript{};
}

TEST(ChatParse, MinimalFile) {
  const ChatTranscript t =
      ParseOk(File("*PAR:\tthe boy is taking cookies .\n"
                   "%mor:\tdet|the n|boy .\n"
                   "*INV:\tokay .\n"));
  ASSERT_EQ(t.utterances.size(), 2u);
  EXPECT_EQ(t.utterances[0].speaker, "PAR");
  EXPECT_EQ(t.utterances[0].text, "the boy is taking cookies");
  EXPECT_EQ(t.utterances[0].line, kFirstBodyLine);
  EXPECT_FALSE(t.utterances[0].excluded);
  EXPECT_EQ(t.utterances[1].speaker, "INV");
  EXPECT_EQ(t.utterances[1].text, "okay");
  EXPECT_EQ(t.utterances[1].line, kFirstBodyLine + 2);
  EXPECT_TRUE(t.has_end);
}

TEST(ChatParse, Participants) {
  const ChatTranscript t = ParseOk(File(""));
  ASSERT_EQ(t.participants.size(), 2u);
  EXPECT_EQ(t.participants[0].code, "PAR");
  EXPECT_EQ(t.participants[0].name, "");
  EXPECT_EQ(t.participants[0].role, "Participant");
  EXPECT_EQ(t.participants[1].code, "INV");
  EXPECT_EQ(t.participants[1].name, "Sue");
  EXPECT_EQ(t.participants[1].role, "Investigator");
  EXPECT_TRUE(t.utterances.empty());
}

TEST(ChatParse, ParticipantsContinuationLineAndSpacedCommas) {
  const ChatTranscript t = ParseOk(
      "@Begin\n"
      "@Participants:\tCHI Eve Target_Child , MOT Sue Mother ,\n"
      "\tCOL Colin Investigator,\n"
      "\t RIC Investigator\n"
      "*RIC:\thi .\n"
      "@End\n");
  ASSERT_EQ(t.participants.size(), 4u);
  EXPECT_EQ(t.participants[2].code, "COL");
  EXPECT_EQ(t.participants[2].name, "Colin");
  EXPECT_EQ(t.participants[3].code, "RIC");
  EXPECT_EQ(t.participants[3].name, "");
  EXPECT_EQ(t.participants[3].role, "Investigator");
  ASSERT_EQ(t.utterances.size(), 1u);
  EXPECT_EQ(t.utterances[0].line, 5u);
}

TEST(ChatParse, ParticipantsAcrossSeveralHeaders) {
  const ChatTranscript t = ParseOk(
      "@Begin\n@Participants:\tCHI Target_Child\n@Participants:\tMOT Mother\n"
      "*MOT:\thi .\n*CHI:\thi .\n@End\n");
  EXPECT_EQ(t.participants.size(), 2u);
  EXPECT_EQ(t.utterances.size(), 2u);
}

TEST(ChatParse, ByteOrderMarkAndCrlf) {
  std::string file = "\xEF\xBB\xBF" + File("*PAR:\thello there .\n*INV:\tyes .\n");
  std::string crlf;
  for (char c : file) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  const ChatTranscript t = ParseOk(crlf);
  ASSERT_EQ(t.utterances.size(), 2u);
  EXPECT_EQ(t.utterances[0].text, "hello there");
  EXPECT_EQ(t.utterances[1].text, "yes");
  EXPECT_EQ(t.utterances[1].line, kFirstBodyLine + 1);
  ASSERT_EQ(t.ids.size(), 2u);
  EXPECT_EQ(t.ids[1].custom, "");  // no '\r' left in the last field
  EXPECT_EQ(t.participants[1].role, "Investigator");
  EXPECT_TRUE(t.has_end);
}

TEST(ChatParse, LoneCrLineEnds) {
  std::string file = File("*PAR:\thello .\n\tagain .\n*INV:\tyes .\n");
  std::replace(file.begin(), file.end(), '\n', '\r');
  const ChatTranscript t = ParseOk(file);
  ASSERT_EQ(t.utterances.size(), 2u);
  EXPECT_EQ(t.utterances[0].text, "hello again");
  EXPECT_EQ(t.utterances[1].line, kFirstBodyLine + 2);
}

TEST(ChatParse, NoTrailingNewline) {
  const ChatTranscript t = ParseOk("@Begin\n@Participants:\tPAR Participant\n*PAR:\tlast words .");
  ASSERT_EQ(t.utterances.size(), 1u);
  EXPECT_EQ(t.utterances[0].text, "last words");
  EXPECT_FALSE(t.has_end);
}

TEST(ChatParse, HeadersBeforeBegin) {
  const ChatTranscript t = ParseOk(
      "@UTF8\n"
      "@PID:\t11312/c-00034743-1\n"
      "@Font:\tCAfont:13:0\n"
      "@Window:\t0_0_600_600\n"
      "@Color words:\tx\n"
      "@Begin\n"
      "@Participants:\tPAR Participant\n"
      "*PAR:\thi .\n"
      "@End\n");
  ASSERT_EQ(t.utterances.size(), 1u);
  EXPECT_EQ(t.utterances[0].line, 8u);
}

TEST(ChatParse, BlankLinesAreSkipped) {
  const ChatTranscript t = ParseOk(File("\n   \n*PAR:\thi .\n\n"));
  ASSERT_EQ(t.utterances.size(), 1u);
  EXPECT_EQ(t.utterances[0].line, kFirstBodyLine + 2);
}

TEST(ChatParse, EmptyUtterancesAreNotReturned) {
  const ChatTranscript t =
      ParseOk(File("*PAR:\txxx .\n"
                   "*PAR:\t0 [=! laughs] .\n"
                   "*PAR:\t&=laughs .\n"
                   "*PAR:\n"
                   "*PAR:\t\n"
                   "*PAR:\tyes .\n"));
  ASSERT_EQ(t.utterances.size(), 1u);
  EXPECT_EQ(t.utterances[0].text, "yes");
  EXPECT_EQ(t.utterances[0].line, kFirstBodyLine + 5);
}

TEST(ChatParse, ExcludedFlag) {
  const ChatTranscript t = ParseOk(File("*PAR:\toh yes . [+ exc]\n*PAR:\tno .\n"));
  ASSERT_EQ(t.utterances.size(), 2u);
  EXPECT_TRUE(t.utterances[0].excluded);
  EXPECT_FALSE(t.utterances[1].excluded);
}

TEST(ChatParse, OptionsArePassedToTheCleaner) {
  ChatCleanOptions options;
  options.verbatim = true;
  options.keep_unknown_as_unk = true;
  const ChatTranscript t = ParseOk(File("*PAR:\tthe [/] the xxx .\n"), options);
  ASSERT_EQ(t.utterances.size(), 1u);
  EXPECT_EQ(t.utterances[0].text, "the the <unk>");
}

TEST(ChatParse, DependentTiersAndTheirContinuationsAreSkipped) {
  const ChatTranscript t =
      ParseOk(File("*PAR:\ta b .\n"
                   "%mor:\tdet|a\n"
                   "\tn|b .\n"
                   "%com:\t*INV:\tnot a tier\n"
                   "%xfoo:\tuser tier\n"
                   "*INV:\tc .\n"));
  ASSERT_EQ(t.utterances.size(), 2u);
  EXPECT_EQ(t.utterances[0].text, "a b");
  EXPECT_EQ(t.utterances[1].text, "c");
  EXPECT_EQ(t.utterances[1].line, kFirstBodyLine + 5);
}

TEST(ChatParse, MidFileHeadersAreTolerated) {
  const ChatTranscript t =
      ParseOk(File("@Comment:\tstart\n"
                   "*PAR:\tone .\n"
                   "@Tape Location:\t625\n"
                   "*INV:\ttwo .\n"
                   "@New Episode\n"
                   "@Time Start:\t10:00\n"
                   "@Blank\n"
                   "@Situation:\tkitchen\n"
                   "@Whatever Unknown Header:\tvalue\n"
                   "*PAR:\tthree .\n"));
  ASSERT_EQ(t.utterances.size(), 3u);
  EXPECT_EQ(t.utterances[2].text, "three");
  EXPECT_EQ(t.utterances[2].line, kFirstBodyLine + 9);
}

TEST(ChatParse, LinesAfterEndAreIgnored) {
  const ChatTranscript t = ParseOk(File("*PAR:\tin .\n") + "*PAR:\tafter .\nnot chat at all\n");
  ASSERT_EQ(t.utterances.size(), 1u);
  EXPECT_TRUE(t.has_end);
}

TEST(ChatParse, MissingEndIsNotAnError) {
  const ChatTranscript t = ParseOk("@UTF8\n@Begin\n@Participants:\tPAR Participant\n*PAR:\thi .\n");
  EXPECT_FALSE(t.has_end);
  EXPECT_EQ(t.utterances.size(), 1u);
}

TEST(ChatParse, SpeakerCodesWithDigitsAndPunctuation) {
  const ChatTranscript t = ParseOk(
      "@Begin\n@Participants:\tIN2 Investigator, A_B'-9 Other\n*IN2:\tx1 .\n*A_B'-9:\tx2 "
      ".\n@End\n");
  ASSERT_EQ(t.utterances.size(), 2u);
  EXPECT_EQ(t.utterances[0].speaker, "IN2");
  EXPECT_EQ(t.utterances[1].speaker, "A_B'-9");
}

TEST(ChatParse, MainTierSeparatorMayBeSpace) {
  const ChatTranscript t = ParseOk(File("*PAR: hello .\n"));
  ASSERT_EQ(t.utterances.size(), 1u);
  EXPECT_EQ(t.utterances[0].text, "hello");
}

TEST(ChatParse, IdWithoutTrailingPipeIsAccepted) {
  const ChatTranscript t = ParseOk(
      "@Begin\n@Participants:\tPAR Participant\n@ID:\teng|c|PAR|1;|f|g|s|Participant|e|x\n@End\n");
  ASSERT_EQ(t.ids.size(), 1u);
  EXPECT_EQ(t.ids[0].custom, "x");
}

// Checklist items 36 and 44.
TEST(ChatParseChecklist, Item36_ContinuationLine) {
  const ChatTranscript t =
      ParseOk(File("*PAR:\t&-uh <the boy> [//] the boy is getting cookies\n"
                   "\tout of the (.) jar . \x15"
                   "2500_7100\x15\n"
                   "*INV:\tmhm .\n"));
  ASSERT_EQ(t.utterances.size(), 2u);
  EXPECT_EQ(t.utterances[0].text, "uh the boy is getting cookies out of the jar");
  EXPECT_EQ(t.utterances[0].line, kFirstBodyLine);
  EXPECT_EQ(t.utterances[1].line, kFirstBodyLine + 2);

  ChatCleanOptions verbatim;
  verbatim.verbatim = true;
  const ChatTranscript v = ParseOk(File("*PAR:\t&-uh <the boy> [//] the boy is getting cookies\n"
                                        "\tout of the (.) jar .\n"),
                                   verbatim);
  ASSERT_EQ(v.utterances.size(), 1u);
  EXPECT_EQ(v.utterances[0].text, "uh the boy the boy is getting cookies out of the jar");
}

TEST(ChatParseChecklist, Item36_ContinuationJoinsWithOneSpace) {
  // A split inside a group and a code; spaces around the break collapse.
  const ChatTranscript t =
      ParseOk(File("*PAR:\t<the   \n"
                   "\t\t  boy> [//]\n"
                   "\t\n"
                   "\tthe girl .\n"));
  ASSERT_EQ(t.utterances.size(), 1u);
  EXPECT_EQ(t.utterances[0].text, "the girl");
}

TEST(ChatParseChecklist, Item44_IdHeader) {
  const ChatTranscript t = ParseOk(File(""));
  ASSERT_EQ(t.ids.size(), 2u);
  const ChatParticipantId& id = t.ids[0];
  EXPECT_EQ(id.language, "eng");
  EXPECT_EQ(id.corpus, "Pitt");
  EXPECT_EQ(id.code, "PAR");
  EXPECT_EQ(id.age, "57;");  // raw CHAT age (years;months.days)
  EXPECT_EQ(id.sex, "male");
  EXPECT_EQ(id.group, "ProbableAD");
  EXPECT_EQ(id.ses, "");
  EXPECT_EQ(id.role, "Participant");
  EXPECT_EQ(id.education, "18");  // field 9
  EXPECT_EQ(id.custom, "");
  EXPECT_EQ(t.ids[1].code, "INV");
  EXPECT_EQ(t.ids[1].role, "Investigator");
}

TEST(ChatParseChecklist, Item44_GemsDoNotBreakUtteranceGrouping) {
  const ChatTranscript t =
      ParseOk(File("@G:\tCookie\n"
                   "*INV:\ttell me what you see .\n"
                   "@Bg:\tpart1\n"
                   "*PAR:\tthe boy .\n"
                   "%mor:\tdet|the n|boy .\n"
                   "@Eg:\tpart1\n"
                   "*PAR:\tthe girl .\n"
                   "@Bg\n"
                   "@Eg\n"
                   "@G:\tOther\n"
                   "*INV:\tgood .\n"));
  ASSERT_EQ(t.utterances.size(), 4u);
  EXPECT_EQ(t.utterances[0].text, "tell me what you see");
  EXPECT_EQ(t.utterances[0].line, kFirstBodyLine + 1);
  EXPECT_EQ(t.utterances[1].text, "the boy");
  EXPECT_EQ(t.utterances[1].line, kFirstBodyLine + 3);
  EXPECT_EQ(t.utterances[2].text, "the girl");
  EXPECT_EQ(t.utterances[2].line, kFirstBodyLine + 6);
  EXPECT_EQ(t.utterances[3].speaker, "INV");
  EXPECT_EQ(t.utterances[3].line, kFirstBodyLine + 10);
}

// ---------------------------------------------------------------------------
// Parse errors
// ---------------------------------------------------------------------------

struct ErrorCase {
  const char* name;
  std::string contents;
  std::size_t line;   // expected line in "t.cha:LINE: "
  const char* words;  // expected substring of the message
};

void PrintTo(const ErrorCase& c, std::ostream* os) { *os << c.name; }

class ChatParseErrors : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(ChatParseErrors, ReportsSourceLineAndProblem) {
  const ErrorCase& c = GetParam();
  const Result<ChatTranscript> r = ParseChat(c.contents, "t.cha");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  const std::string prefix = "t.cha:" + std::to_string(c.line) + ": ";
  EXPECT_EQ(r.status().message().rfind(prefix, 0), 0u) << r.status().message();
  EXPECT_NE(r.status().message().find(c.words), std::string::npos) << r.status().message();
}

const std::string kHead = "@UTF8\n@Begin\n@Participants:\tPAR Participant\n";  // 3 lines

std::vector<ErrorCase> ErrorCases() {
  return {
      {"EmptyFile", "", 1, "empty file"},
      {"WhitespaceOnlyFile", " \n\t\r\n", 1, "empty file"},
      {"BomOnlyFile", "\xEF\xBB\xBF", 1, "empty file"},
      {"InvalidUtf8Byte", kHead + "*PAR:\tok .\n*PAR:\tbad \xff byte .\n@End\n", 5,
       "invalid UTF-8"},
      {"InvalidUtf8Overlong", kHead + "*PAR:\t\xC0\xAF .\n", 4, "invalid UTF-8"},
      {"InvalidUtf8Surrogate", kHead + "@Comment:\t\xED\xA0\x80\n", 4, "invalid UTF-8"},
      {"InvalidUtf8TruncatedAtEnd", kHead + "*PAR:\tcaf\xC3", 4, "invalid UTF-8"},
      {"InvalidUtf8BadContinuation", "@UTF8\n\xE2\x82x\n", 2, "invalid UTF-8"},
      {"InvalidUtf8AfterCrlf", "@UTF8\r\n@Begin\r\n\x80\r\n", 3, "invalid UTF-8"},
      {"MainTierBeforeBegin", "@UTF8\n@Participants:\tPAR Participant\n*PAR:\thi .\n@Begin\n", 3,
       "no @Begin before first tier"},
      {"DependentTierBeforeBegin", "@UTF8\n%com:\tnote\n@Begin\n", 2,
       "no @Begin before first tier"},
      {"NoBeginAtAll", "@UTF8\n@Participants:\tPAR Participant\n@End\n", 3, "no @Begin"},
      {"NoColonAfterCode", kHead + "*PAR\thello .\n", 4, "no ':' after the code"},
      {"NoColonEndOfLine", kHead + "*PAR\n", 4, "no ':' after the code"},
      {"LowercaseCode", kHead + "*par:\thello .\n", 4, "bad speaker code"},
      {"CodeTooLong", kHead + "*ABCDEFGH:\thello .\n", 4, "bad speaker code"},
      {"EmptyCode", kHead + "*:\thello .\n", 4, "bad speaker code"},
      {"UndeclaredSpeaker", kHead + "*PAR:\thi .\n*INV:\thello .\n", 5,
       "\"INV\" is not declared in @Participants"},
      {"NoParticipantsHeader", "@Begin\n*PAR:\thi .\n", 2, "not declared in @Participants"},
      {"IdTooFewFields", kHead + "@ID:\teng|Pitt|PAR|57;|male|\n", 4, "malformed @ID"},
      {"IdNineFieldsWithTrailingPipe", kHead + "@ID:\teng|Pitt|PAR|57;|male|g|s|r|e|\n", 4,
       "found 9"},
      {"IdEmptyCode", kHead + "@ID:\teng|Pitt||57;|male|||Participant|||\n", 4, "malformed @ID"},
      {"IdEmpty", kHead + "@ID:\n", 4, "malformed @ID"},
      {"ParticipantWithoutRole", "@Begin\n@Participants:\tPAR, INV Investigator\n", 2,
       "malformed @Participants entry \"PAR\""},
      {"ParticipantBadCode", "@Begin\n@Participants:\tpar Participant\n", 2,
       "malformed @Participants entry"},
      {"UnexpectedLine", kHead + "*PAR:\thi .\nthis is not chat\n", 5, "unexpected line"},
      {"IndentedWithSpaces", kHead + "  *PAR:\thi .\n", 4, "unexpected line"},
      {"OrphanContinuationAtStart", "\tcontinued\n@Begin\n", 1, "no line to continue"},
      {"OrphanContinuationAfterBlank", kHead + "*PAR:\thi .\n\n\tmore .\n", 6,
       "no line to continue"},
      {"HeaderWithoutName", kHead + "@:\tvalue\n", 4, "malformed header"},
      {"ErrorLineCountsContinuations", kHead + "*PAR:\thi\n\tthere .\n*XYZ:\tno .\n", 6, "\"XYZ\""},
      {"ErrorLineWithCrlf", "@Begin\r\n@Participants:\tPAR Participant\r\n\r\n*INV:\tx .\r\n", 4,
       "\"INV\""},
  };
}

INSTANTIATE_TEST_SUITE_P(, ChatParseErrors, ::testing::ValuesIn(ErrorCases()),
                         [](const ::testing::TestParamInfo<ErrorCase>& info) {
                           return std::string(info.param.name);
                         });

TEST(ChatParseErrorsSource, MessageUsesTheGivenSource) {
  const Result<ChatTranscript> r = ParseChat("", "/data/eve.cha");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "/data/eve.cha:1: empty file");
}

// ---------------------------------------------------------------------------
// The real file: CHILDES Brown/Eve 010600a.cha
// ---------------------------------------------------------------------------

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class ChatParseEve : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    contents_ = new std::string(ReadWholeFile(testing::SourcePath("tests/fixtures/chat/eve.cha")));
  }
  static void TearDownTestSuite() {
    delete contents_;
    contents_ = nullptr;
  }

  // The physical line `n` (1-based) of the fixture.
  static std::string Line(std::size_t n) {
    std::istringstream in(*contents_);
    std::string line;
    for (std::size_t i = 0; i < n && std::getline(in, line); ++i) {
    }
    return line;
  }

  const ChatUtterance* At(const ChatTranscript& t, std::size_t line) {
    for (const ChatUtterance& u : t.utterances) {
      if (u.line == line) return &u;
    }
    return nullptr;
  }

  static std::string* contents_;
};
std::string* ChatParseEve::contents_ = nullptr;

TEST_F(ChatParseEve, ParsesWithoutErrors) {
  ASSERT_FALSE(contents_->empty()) << "fixture missing";
  const Result<ChatTranscript> r = ParseChat(*contents_, "eve.cha");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->has_end);
}

TEST_F(ChatParseEve, Participants) {
  const ChatTranscript t = ParseOk(*contents_);
  ASSERT_EQ(t.participants.size(), 4u);
  const char* codes[] = {"CHI", "MOT", "COL", "RIC"};
  const char* names[] = {"Eve", "Sue", "Colin", "Richard"};
  const char* roles[] = {"Target_Child", "Mother", "Investigator", "Investigator"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(t.participants[i].code, codes[i]);
    EXPECT_EQ(t.participants[i].name, names[i]);
    EXPECT_EQ(t.participants[i].role, roles[i]);
  }
  ASSERT_EQ(t.ids.size(), 4u);
  EXPECT_EQ(t.ids[0].language, "eng");
  EXPECT_EQ(t.ids[0].corpus, "Brown");
  EXPECT_EQ(t.ids[0].code, "CHI");
  EXPECT_EQ(t.ids[0].age, "1;06.00");
  EXPECT_EQ(t.ids[0].sex, "female");
  EXPECT_EQ(t.ids[0].role, "Target_Child");
  EXPECT_EQ(t.ids[1].code, "MOT");
  EXPECT_EQ(t.ids[3].code, "RIC");
  EXPECT_EQ(t.ids[3].role, "Investigator");
}

TEST_F(ChatParseEve, UtteranceCount) {
  const ChatTranscript t = ParseOk(*contents_);
  // 1588 main tiers; 40 clean to nothing: 38 hold only xxx, terminators and
  // postcodes (e.g. "xxx . [+ RES]") and 2 are "0 ." (action, no speech).
  EXPECT_EQ(t.utterances.size(), 1548u);
  std::size_t speakers[4] = {};
  for (const ChatUtterance& u : t.utterances) {
    for (int i = 0; i < 4; ++i) {
      if (u.speaker == t.participants[i].code) ++speakers[i];
    }
  }
  EXPECT_GT(speakers[0], 500u);  // CHI
  EXPECT_GT(speakers[1], 500u);  // MOT
  EXPECT_EQ(speakers[0] + speakers[1] + speakers[2] + speakers[3], t.utterances.size());

  ChatCleanOptions unk;
  unk.keep_unknown_as_unk = true;
  EXPECT_EQ(ParseOk(*contents_, unk).utterances.size(), 1586u);  // all but the two "0 ."
}

TEST_F(ChatParseEve, LinesPointAtTheirMainTier) {
  const ChatTranscript t = ParseOk(*contents_);
  std::istringstream in(*contents_);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::size_t previous = 0;
  for (const ChatUtterance& u : t.utterances) {
    ASSERT_GT(u.line, previous);
    ASSERT_LE(u.line, lines.size());
    EXPECT_EQ(lines[u.line - 1].rfind("*" + u.speaker + ":\t", 0), 0u) << u.line;
    previous = u.line;
  }
}

TEST_F(ChatParseEve, SpecificUtterances) {
  const ChatTranscript t = ParseOk(*contents_);
  struct Expected {
    std::size_t line;
    const char* speaker;
    const char* text;
  };
  const Expected expected[] = {
      {13, "CHI", "more cookie"},                       // more cookie . [+ IMP]
      {20, "MOT", "how about another graham cracker"},  // how_about another graham_cracker ?
      {51, "MOT", "oh I took it"},                      // oh (.) ‡ I took it .
      {93, "CHI", "that"},                              // xxx (th)at ?
      {140, "MOT", "who are you calling Eve"},          // who are you calling (.) „ Eve ?
      {160, "MOT", "call Grandma and talk"},            // call Grandma and talk +...
      {194, "MOT", "there's a cookie on the table with the rest of your crackers"},
      {206, "CHI", "there"},                      // there [!!] .
      {296, "CHI", "little"},                     // <little little little> [/] little .
      {455, "CHI", "a fly"},                      // a [?] fly [= flyswatter] .
      {916, "CHI", "choo choo"},                  // <choo_choochoo_choo> [/] choo_choo .
      {994, "CHI", "quack"},                      // quack@o [/] quack@o . [+ RES]
      {1863, "CHI", "you find it"},               // you <find it xxx> [//] find it .
      {2553, "CHI", "um juice"},                  // juice [/] &-um juice [/] juice .
      {2600, "MOT", "you're not having coffee"},  // coffee [//] you're not having ...
      {2685, "CHI", "the paper"},                 // de [: the] paper .
      {3316, "CHI", "Humpty Dumpty"},             // <Humpty_Dumpty > [/] Humpty_Dumpty .
      {3433, "CHI", "a milk"},                    // <a milk> [/] a milk [= ...] .
      {3661, "CHI", "laiby sing"},                // laiby@c [= music] sing .
      {4487, "CHI", "like to swing"},             // like a [: to] swing . [+ IMIT]
      {4506, "CHI", "that"},                      // &~ss that ?
  };
  for (const Expected& e : expected) {
    const ChatUtterance* u = At(t, e.line);
    ASSERT_NE(u, nullptr) << "no utterance at line " << e.line << ": " << Line(e.line);
    EXPECT_EQ(u->speaker, e.speaker) << e.line;
    EXPECT_EQ(u->text, e.text) << Line(e.line);
  }
  // "xxx . [+ RES]" cleans to nothing and is not returned.
  EXPECT_EQ(At(t, 149), nullptr) << Line(149);

  ChatCleanOptions verbatim;
  verbatim.verbatim = true;
  const ChatTranscript v = ParseOk(*contents_, verbatim);
  EXPECT_EQ(At(v, 2553)->text, "juice um juice juice");
  EXPECT_EQ(At(v, 2685)->text, "de paper");
  EXPECT_EQ(At(v, 194)->text,
            "there's a cookie on the table in the room on the table with the rest of your "
            "crackers");
  EXPECT_EQ(v.utterances.size(), t.utterances.size());
}

TEST_F(ChatParseEve, NoMarkupLeft) {
  for (bool verbatim : {false, true}) {
    ChatCleanOptions options;
    options.verbatim = verbatim;
    const ChatTranscript t = ParseOk(*contents_, options);
    for (const ChatUtterance& u : t.utterances) {
      const std::string& s = u.text;
      ASSERT_FALSE(s.empty()) << u.line;
      EXPECT_EQ(s.find_first_of("[]<>&@\x15()+_:^\"*=%$|/{}.?!,;\t\r\n"), std::string::npos)
          << u.line << ": " << s;
      for (const char* mark : {"‡", "„", "“", "”", "⌈", "⌉", "⌊", "⌋", "↑", "↓", "→"}) {
        EXPECT_EQ(s.find(mark), std::string::npos) << u.line << ": " << s;
      }
      EXPECT_NE(s.front(), ' ');
      EXPECT_NE(s.back(), ' ');
      EXPECT_EQ(s.find("  "), std::string::npos) << u.line;
      EXPECT_EQ(s.find("xxx"), std::string::npos) << u.line;
    }
  }
}

}  // namespace
}  // namespace screener
