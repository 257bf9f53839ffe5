// API errors as plain sentences for a clinician: what happened and what to do.
// Every sentence about a turn says the typed answer is kept, because it is
// (drafts.ts): nothing is cleared until the server acknowledges the turn.

import { ApiError } from "./api.js";

export function explain(e: unknown): string {
  if (!(e instanceof ApiError)) return "Something went wrong in the page. Reload it; typed answers are kept.";
  switch (e.status) {
    case 0:
      return "The server cannot be reached. Check the network, then submit again; your answer is kept.";
    case 400:
      return `The server did not accept this: ${e.detail}. Correct it and submit again.`;
    case 401:
      return "Your sign-in is not valid (wrong, expired or revoked token). Sign in again; your typed answer is kept.";
    case 404:
      return "This session was not found. It may have been opened with another clinician's token.";
    case 409:
      return conflict(e);
    case 413:
      return "The answer is too long for the server. It is kept in the box: shorten it and submit again.";
    case 429: {
      const wait = e.retryAfterS ?? 1;
      return `Too many requests at once. Wait ${wait} second${wait === 1 ? "" : "s"} and submit again; your answer is kept.`;
    }
    case 503:
      return "The server cannot save right now. Your answer is kept; submit again in a moment.";
    default:
      return `The server had a problem (HTTP ${e.status}). Your answer is kept; submit again, and tell the operator if it persists.`;
  }
}

function conflict(e: ApiError): string {
  switch (e.reason) {
    case "turn-out-of-order":
    case "turn-conflict":
      return "This session changed elsewhere (another window or device). Reload the session to continue; your typed answer is kept.";
    case "question-not-askable":
      return `That question cannot be asked now: ${e.detail}. Pick another one.`;
    case "not-pending-question":
      return "The suggested question changed. Reload the session; your typed answer is kept.";
    case "session-ended":
      return "This session has ended; it can be read but takes no more answers.";
    case "screening-finished":
      return "The question budget is used up. End the session to see the summary.";
    case "session-stale":
      return "This session was started with another model and cannot continue. Its transcript can still be read.";
    default:
      return `The server refused this: ${e.detail}.`;
  }
}

// What a bundle's training corpus is, from its manifest's corpus.source.
export function sourceText(source: string | undefined): string {
  if (source === "synthetic") return "synthetic conversations (generated, not real people): figures show that the method works, not how it screens real patients";
  if (source === "real") return "real transcripts";
  return "not recorded (the corpus was imported without --source)";
}
