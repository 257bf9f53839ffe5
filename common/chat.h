// TalkBank CHAT (.cha) reader: headers and main tiers into plain-word utterances.
//
// What it keeps and drops follows docs/chat-import.md (the product's reading of
// the CHAT manual, with the full rule list): dependent tiers (%mor, %gra, %com,
// ...) are skipped, mid-file headers (@Comment, @G, @Bg/@Eg, @Tape Location, ...)
// are tolerated, continuation lines (leading TAB) are joined, and CHAT markup is
// turned into plain words. Fillers (&-uh, &-um, um@fp, legacy bare &uh) are kept
// as the filler word because the encoders use them as markers.
//
// Both functions are single passes over the input without regexes; the cost is
// linear in the input size (several million main tiers a second on one core).
//
// Thread-safety: pure functions.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

namespace screener {

struct ChatCleanOptions {
  // Clean mode (default): retraced material ([/] [//] [///] [/-] [/?]) and [e]
  // material are dropped, [: target] / [:: target] replacements are used, and
  // [x N] material is kept once. Verbatim mode keeps retraced and [e] words and
  // the original word of a replacement, and writes [x N] material N times (at
  // most 100).
  bool verbatim = false;
  // Write untranscribed xxx/yyy/www as "<unk>" instead of dropping them.
  bool keep_unknown_as_unk = false;
};

struct ChatCleanResult {
  std::string text;       // plain words separated by single spaces; may be empty
  bool excluded = false;  // the line carried the [+ exc] postcode
};

// Cleans the content of one main tier (the part after "*SPK:\t"), e.g.
// "&-uh <the boy> [//] the girl is ." -> "uh the girl is". Bracket codes act on
// the preceding word or <group> (groups nest, codes chain left to right).
// Never fails: malformed markup is dropped (an unterminated "[" or media bullet
// drops the rest of the line; a stray ">" is ignored). Input is not validated
// as UTF-8 (ParseChat does that); undecodable bytes are copied through.
ChatCleanResult CleanChatUtterance(std::string_view content, const ChatCleanOptions& options = {});

// One @ID header: lang|corpus|code|age|sex|group|SES|role|education|custom|
// Fields are as written, trimmed of spaces (age stays in CHAT form, e.g. "57;"
// or "1;06.00"). Pitt files hold the diagnosis in `group`; third-party scripts
// read `education` (field 9) as MMSE, so do not rely on its meaning.
struct ChatParticipantId {
  std::string language, corpus, code, age, sex, group, ses, role, education, custom;
};

struct ChatParticipant {
  std::string code;  // "PAR"
  std::string name;  // may be empty (entry "CODE Role"); middle words joined by a space
  std::string role;  // "Participant", "Investigator", "Target_Child", ...
};

struct ChatUtterance {
  std::string speaker;   // speaker code, e.g. "PAR"
  std::string text;      // cleaned, never empty (empty utterances are not returned)
  std::size_t line = 0;  // 1-based line number of the "*SPK:" line
  bool excluded = false;
};

struct ChatTranscript {
  std::vector<ChatParticipant> participants;  // from @Participants (all such headers)
  std::vector<ChatParticipantId> ids;         // from @ID, in file order
  std::vector<ChatUtterance> utterances;      // main tiers in file order
  bool has_end = false;                       // an @End line was seen (lines after it are ignored)
};

// Parses a whole CHAT file. `source` (a path) prefixes error messages, which
// name "source:line: problem" with the 1-based physical line (kInvalidArgument).
// Accepts a UTF-8 BOM, LF / CRLF / CR line ends, any headers before @Begin, and
// continuation lines (leading TAB) joined to the previous line with one space.
// Errors: an empty (or blank) file; invalid UTF-8 (line of the first bad byte);
// a main or dependent tier before @Begin ("no @Begin before first tier"); no
// @Begin in the file at all (reported at the last line); a main tier without
// "*CODE:" form or with a bad code (1-7 of A-Z 0-9 _ ' -); a speaker code not
// declared in @Participants; a malformed @Participants entry; an @ID with
// fewer than 10 fields or an empty code; a line that is not a header, tier,
// continuation or blank line; a continuation line with nothing to continue.
Result<ChatTranscript> ParseChat(std::string_view contents, std::string_view source,
                                 const ChatCleanOptions& options = {});

}  // namespace screener
