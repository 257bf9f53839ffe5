// A session as transcript lines, the same JSONL as `screener sessions
// export` (docs/formats.md): one interviewer line and one participant line
// per turn, keys in the documented order, the interviewer's text as asked.

import type { SessionDetail } from "./api.js";

export function exportLines(s: SessionDetail): string[] {
  if (s.mode !== "live") return [];
  const lines: string[] = [];
  for (const t of s.transcript) {
    lines.push(
      JSON.stringify({
        participant: s.participant_ref,
        conversation: s.session_id,
        turn: 2 * t.turn - 1,
        speaker: "interviewer",
        text: t.question_text || t.question_id,
        question_id: t.question_id,
        chosen_by: t.chosen_by ?? "agent",
      }),
    );
    lines.push(
      JSON.stringify({
        participant: s.participant_ref,
        conversation: s.session_id,
        turn: 2 * t.turn,
        speaker: "participant",
        text: t.response_text,
      }),
    );
  }
  return lines;
}
